// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Strict JSON parsing with field paths in every message, typed readers and atomic writes.
#include "json_document.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace tron::io::detail {
namespace {

// Builds the document while tracking where it is (object keys, array indices), so that
// errors the lexer finds (a number overflowing a double) and duplicate keys name their field.
class PathTrackingSax {
 public:
  using number_integer_t = Json::number_integer_t;
  using number_unsigned_t = Json::number_unsigned_t;
  using number_float_t = Json::number_float_t;
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  bool null() { return add(Json(nullptr)); }
  bool boolean(bool value) { return add(Json(value)); }
  bool number_integer(number_integer_t value) { return add(Json(value)); }
  bool number_unsigned(number_unsigned_t value) { return add(Json(value)); }
  bool number_float(number_float_t value, const string_t& /*text*/) { return add(Json(value)); }
  bool string(string_t& value) { return add(Json(std::move(value))); }
  bool binary(binary_t& /*value*/) { return add(Json(nullptr)); }

  bool start_object(std::size_t /*size*/) { return open(Json::object(), false); }
  bool key(string_t& name) {
    Frame& frame = frames_.back();
    frame.key = name;
    if (!frame.keys.insert(name).second) {
      error_ = path() + ": duplicate key";
      return false;
    }
    return true;
  }
  bool end_object() {
    frames_.pop_back();
    return true;
  }
  bool start_array(std::size_t /*size*/) { return open(Json::array(), true); }
  bool end_array() {
    frames_.pop_back();
    return true;
  }

  bool parse_error(std::size_t /*position*/,
                   const std::string& last_token,
                   const nlohmann::detail::exception& ex) {
    if (ex.id == 406) {  // number overflow: the lexer saw a number that is +-inf as a double
      if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
      error_ = path() + ": number " + last_token + " overflows a double (not finite)";
    } else {
      std::string what = ex.what();
      const auto bracket = what.find("] ");  // drop the "[json.exception.parse_error.101] "
      if (bracket != std::string::npos) what = what.substr(bracket + 2);
      error_ = "invalid JSON: " + what;
    }
    return false;
  }

  Json& root() { return root_; }
  const std::string& error() const { return error_; }

 private:
  struct Frame {
    Json* container = nullptr;
    bool array = false;
    long index = -1;
    std::string key;
    std::set<std::string> keys;
  };

  Json* insert(Json value) {
    if (frames_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    Frame& frame = frames_.back();
    if (frame.array) {
      ++frame.index;
      frame.container->push_back(std::move(value));
      return &frame.container->back();
    }
    Json& slot = (*frame.container)[frame.key];
    slot = std::move(value);
    return &slot;
  }
  bool add(Json value) {
    insert(std::move(value));
    return true;
  }
  bool open(Json empty, bool array) {
    Json* container = insert(std::move(empty));
    Frame frame;
    frame.container = container;
    frame.array = array;
    frames_.push_back(std::move(frame));
    return true;
  }
  std::string path() const {
    std::string out;
    for (const Frame& frame : frames_) {
      if (frame.array) {
        if (frame.index >= 0) out = join(out, static_cast<std::size_t>(frame.index));
      } else if (!frame.key.empty() || !frame.keys.empty()) {
        out = join(out, frame.key);
      }
    }
    return out.empty() ? std::string("(document)") : out;
  }

  Json root_;
  std::vector<Frame> frames_;
  std::string error_;
};

bool is_scalar(const Json& value) { return !value.is_object() && !value.is_array(); }

void dump_into(const Json& value, int indent, std::string& out) {
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  if (value.is_object()) {
    if (value.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    bool first = true;
    for (auto it = value.begin(); it != value.end(); ++it) {
      if (!first) out += ",\n";
      first = false;
      out += pad + Json(it.key()).dump() + ": ";
      dump_into(it.value(), indent + 2, out);
    }
    out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "}";
    return;
  }
  if (value.is_array()) {
    bool all_scalar = true;
    for (const Json& item : value) all_scalar = all_scalar && is_scalar(item);
    if (all_scalar) {
      out += '[';
      bool first_item = true;
      for (const Json& item : value) {
        if (!first_item) out += ", ";
        first_item = false;
        out += item.dump(-1, ' ', false, Json::error_handler_t::replace);
      }
      out += ']';
      return;
    }
    out += "[\n";
    bool first = true;
    for (const Json& item : value) {
      if (!first) out += ",\n";
      first = false;
      out += pad;
      dump_into(item, indent + 2, out);
    }
    out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "]";
    return;
  }
  out += value.dump(-1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace

Json parse_json(std::string_view text) {
  PathTrackingSax sax;
  const bool ok = Json::sax_parse(text.begin(), text.end(), &sax);
  if (!ok) {
    throw std::invalid_argument(sax.error().empty() ? std::string("invalid JSON") : sax.error());
  }
  return std::move(sax.root());
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::invalid_argument(path + ": cannot read file (" + std::strerror(errno) + ")");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::invalid_argument(path + ": cannot read file (read error)");
  return text.str();
}

void fail(const std::string& path, const std::string& message) {
  throw std::invalid_argument(path + ": " + message);
}

std::string type_word(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::object: return "an object";
    case Json::value_t::array: return "an array";
    case Json::value_t::string: return "a string";
    case Json::value_t::boolean: return "a boolean";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float: return "a number";
    case Json::value_t::binary: return "binary data";
    case Json::value_t::discarded: return "nothing";
  }
  return "unknown";
}

std::string join(const std::string& parent, std::string_view key) {
  if (parent.empty()) return std::string(key);
  std::string out = parent;
  out += '.';
  out += key;
  return out;
}

std::string join(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

void check_fields(const Json& object,
                  const std::string& path,
                  std::initializer_list<std::string_view> allowed) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool known = false;
    for (std::string_view name : allowed) known = known || it.key() == name;
    if (!known) {
      std::string list;
      for (std::string_view name : allowed) {
        if (!list.empty()) list += ", ";
        list += name;
      }
      fail(join(path, it.key()), "unknown field (expected one of: " + list + ")");
    }
  }
}

void expect_object(const Json& value, const std::string& path) {
  if (!value.is_object()) fail(path, "expected an object, got " + type_word(value));
}

double read_number(const Json& value, const std::string& path) {
  if (!value.is_number()) fail(path, "expected a number, got " + type_word(value));
  const double number = value.get<double>();
  if (!std::isfinite(number)) fail(path, "not a finite number");
  return number;
}

Eigen::VectorXd read_vector(const Json& value, const std::string& path, int size) {
  if (!value.is_array()) fail(path, "expected an array of numbers, got " + type_word(value));
  const int got = static_cast<int>(value.size());
  if (size >= 0 && got != size) {
    fail(path, "expected " + std::to_string(size) + (size == 1 ? " number" : " numbers") +
                   ", got " + std::to_string(got));
  }
  if (size < 0 && got < 1) fail(path, "expected at least 1 number, got 0");
  Eigen::VectorXd v(got);
  for (int i = 0; i < got; ++i) v(i) = read_number(value[static_cast<std::size_t>(i)], join(path, i));
  return v;
}

Eigen::MatrixXd read_matrix(const Json& value, const std::string& path, int rows, int cols) {
  if (!value.is_array()) {
    fail(path, "expected an array of rows (arrays of numbers), got " + type_word(value));
  }
  const int got_rows = static_cast<int>(value.size());
  if (rows >= 0 && got_rows != rows) {
    fail(path, "expected " + std::to_string(rows) + (rows == 1 ? " row" : " rows") + ", got " +
                   std::to_string(got_rows));
  }
  if (rows < 0 && got_rows < 1) fail(path, "expected at least 1 row, got 0");
  if (cols < 0) {
    const Json& first = value[0];
    if (!first.is_array()) {
      fail(join(path, std::size_t{0}), "expected an array of numbers, got " + type_word(first));
    }
    cols = static_cast<int>(first.size());
    if (cols < 1) fail(join(path, std::size_t{0}), "expected at least 1 number, got 0");
  }
  Eigen::MatrixXd m(got_rows, cols);
  for (int r = 0; r < got_rows; ++r) {
    m.row(r) = read_vector(value[static_cast<std::size_t>(r)], join(path, r), cols).transpose();
  }
  return m;
}

Json number_or_null(double value) { return std::isfinite(value) ? Json(value) : Json(nullptr); }

Json to_json(const Eigen::Ref<const Eigen::VectorXd>& v) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(number_or_null(v(i)));
  return out;
}

Json matrix_rows_to_json(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  Json out = Json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) out.push_back(to_json(m.row(r).transpose()));
  return out;
}

Json matrix_columns_to_json(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  Json out = Json::array();
  for (Eigen::Index c = 0; c < m.cols(); ++c) out.push_back(to_json(m.col(c)));
  return out;
}

std::string dump_pretty(const Json& value) {
  std::string out;
  dump_into(value, 0, out);
  out += '\n';
  return out;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? std::string(".") : path.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  if (base.empty()) throw std::runtime_error(path + ": not a file name");
  std::string temp = (slash == std::string::npos ? std::string() : dir) + "." + base + ".tmp.XXXXXX";
  std::vector<char> name(temp.begin(), temp.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) {
    throw std::runtime_error(path + ": cannot create a file in " + dir + " (" +
                             std::strerror(errno) + ")");
  }
  temp.assign(name.data());
  auto give_up = [&](const char* what) {
    const int saved = errno;
    ::close(fd);
    ::unlink(temp.c_str());
    throw std::runtime_error(path + ": " + what + " (" + std::strerror(saved) + ")");
  };
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      give_up("write failed");
    }
    written += static_cast<std::size_t>(n);
  }
  // mkstemp makes the file 0600; results are ordinary files, readable as the umask allows.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  if (::fsync(fd) != 0) give_up("fsync failed");
  if (::close(fd) != 0) {
    const int saved = errno;
    ::unlink(temp.c_str());
    throw std::runtime_error(path + ": close failed (" + std::strerror(saved) + ")");
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    ::unlink(temp.c_str());
    throw std::runtime_error(path + ": cannot rename the temporary file into place (" +
                             std::strerror(saved) + ")");
  }
}

}  // namespace tron::io::detail
