// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Placeholder translation unit so the experiments library exists before the tasks land.
namespace tron::experiments {}
