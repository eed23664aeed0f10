// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Private helpers of the JSON readers and writers: a strict parser that names the field path of
// every error (numbers overflowing a double, duplicate keys), typed field readers that throw
// std::invalid_argument("PATH: message"), and a writer that keeps arrays of numbers on one line.
#pragma once

#include <Eigen/Core>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace tron::io::detail {

using Json = nlohmann::ordered_json;

/// Parses JSON text. Throws std::invalid_argument with a one-line message: a syntax error with
/// its line and column, `PATH: number ... overflows a double`, or `PATH: duplicate key`.
Json parse_json(std::string_view text);

/// Reads a whole file; throws std::invalid_argument("PATH: cannot read file (reason)").
std::string read_text_file(const std::string& path);

/// Throws std::invalid_argument(path + ": " + message).
[[noreturn]] void fail(const std::string& path, const std::string& message);

/// "a string", "null", "a boolean", "an object", "an array", "a number".
std::string type_word(const Json& value);

/// `parent.key` (or `key` at the root).
std::string join(const std::string& parent, std::string_view key);
/// `parent[index]`.
std::string join(const std::string& parent, std::size_t index);

/// Fails on the first key of `object` that is not in `allowed` ("unknown field").
void check_fields(const Json& object,
                  const std::string& path,
                  std::initializer_list<std::string_view> allowed);

/// Fails unless `value` is an object.
void expect_object(const Json& value, const std::string& path);

/// A finite number.
double read_number(const Json& value, const std::string& path);

/// An array of finite numbers; size must be `size` (or >= 1 when size < 0).
Eigen::VectorXd read_vector(const Json& value, const std::string& path, int size);

/// An array of `rows` arrays of `cols` finite numbers (rows/cols < 0: any >= 1, rectangular).
Eigen::MatrixXd read_matrix(const Json& value, const std::string& path, int rows, int cols);

/// JSON of a vector / of a matrix as an array of rows; non-finite entries become null.
Json to_json(const Eigen::Ref<const Eigen::VectorXd>& v);
Json matrix_rows_to_json(const Eigen::Ref<const Eigen::MatrixXd>& m);
/// Array of the columns of m (a trajectory stored column-wise), one array per column.
Json matrix_columns_to_json(const Eigen::Ref<const Eigen::MatrixXd>& m);
/// A number, or null when it is not finite.
Json number_or_null(double value);

/// Pretty text: objects and arrays of containers one entry per line, arrays of scalars inline.
std::string dump_pretty(const Json& value);

/// Writes `text` to `path` atomically: a temporary file in the same directory, flushed and
/// synced, then renamed over `path`. On failure nothing is left behind and
/// std::runtime_error names the path and the reason.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace tron::io::detail
