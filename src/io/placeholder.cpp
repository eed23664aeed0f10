// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Placeholder translation unit so the io library exists before the JSON reader lands.
namespace tron::io {}
