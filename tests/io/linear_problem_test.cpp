// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The linear problem format: what parses, exact round trips, and one test per rejection rule
// (each message is one line that starts with the field path).
#include "tron/io/linear_problem.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tron::io {
namespace {

// A valid problem (n = 2, m = 1) as top-level fields of raw JSON text; tests override or drop
// fields to build each invalid variant.
const std::vector<std::pair<std::string, std::string>>& base_fields() {
  static const std::vector<std::pair<std::string, std::string>> fields = {
      {"horizon", "3"},
      {"x0", "[1.0, -0.5]"},
      {"A", "[[1, 0.1], [0, 1]]"},
      {"B", "[[0.005], [0.1]]"},
      {"c", "[0, 0.01]"},
      {"stage",
       R"({"Q": [[1, 0], [0, 2]], "R": [[0.1]], "x_ref": [0.5, 0], "u_ref": [0.2],
           "l1_x": [0, 0.3], "l1_u": [0.5],
           "max_terms": [[{"ax": [1, 0], "b": -1}, {"ax": [-1, 0], "au": [0.5]}, {}],
                         [{"au": [1]}, {"au": [-1], "b": 0.25}]]})"},
      {"terminal",
       R"({"Q": [[10, 1], [1, 10]], "x_ref": [1, 0], "l1_x": [1, 0],
           "max_terms": [[{"ax": [0, 1]}, {"ax": [0, -1], "b": 0.1}]]})"}};
  return fields;
}

// The base document with some fields replaced (value "" removes the field); new names are
// appended.
std::string document(const std::map<std::string, std::string>& changes = {}) {
  std::ostringstream out;
  out << "{";
  bool first = true;
  auto emit = [&](const std::string& name, const std::string& value) {
    if (value.empty()) return;
    out << (first ? "" : ",\n") << "\"" << name << "\": " << value;
    first = false;
  };
  for (const auto& [name, value] : base_fields()) {
    const auto it = changes.find(name);
    emit(name, it == changes.end() ? value : it->second);
  }
  for (const auto& [name, value] : changes) {
    bool known = false;
    for (const auto& field : base_fields()) known = known || field.first == name;
    if (!known) emit(name, value);
  }
  out << "}";
  return out.str();
}

std::string rejection(const std::string& text) {
  try {
    (void)parse_linear_problem(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<accepted>";
}

// The message must be one line starting with `expected_start` (the field path and the rule).
#define EXPECT_REJECTED(text, expected_start)                                  \
  do {                                                                         \
    const std::string message_ = rejection(text);                              \
    EXPECT_EQ(message_.rfind(expected_start, 0), 0u)                           \
        << "message: " << message_ << "\nexpected start: " << (expected_start); \
    EXPECT_EQ(message_.find('\n'), std::string::npos) << message_;             \
  } while (0)

TEST(LinearProblemFormat, ParsesEveryField) {
  const LinearProblemSpec spec = parse_linear_problem(document());
  EXPECT_EQ(spec.horizon, 3);
  EXPECT_EQ(spec.state_dim(), 2);
  EXPECT_EQ(spec.control_dim(), 1);
  EXPECT_EQ(spec.x0, Eigen::Vector2d(1.0, -0.5));
  EXPECT_EQ(spec.A(0, 1), 0.1);
  EXPECT_EQ(spec.B(1, 0), 0.1);
  EXPECT_EQ(spec.c(1), 0.01);
  EXPECT_EQ(spec.stage.Q(1, 1), 2.0);
  EXPECT_EQ(spec.stage.R(0, 0), 0.1);
  EXPECT_EQ(spec.stage.x_ref(0), 0.5);
  EXPECT_EQ(spec.stage.u_ref(0), 0.2);
  EXPECT_EQ(spec.stage.l1_x(1), 0.3);
  EXPECT_EQ(spec.stage.l1_u(0), 0.5);
  ASSERT_EQ(spec.stage.max_terms.size(), 2u);
  ASSERT_EQ(spec.stage.max_terms[0].size(), 3u);
  EXPECT_EQ(spec.stage.max_terms[0][0].b, -1.0);
  EXPECT_EQ(spec.stage.max_terms[0][0].au.size(), 0);  // absent = zeros
  EXPECT_EQ(spec.stage.max_terms[0][1].au(0), 0.5);
  EXPECT_EQ(spec.stage.max_terms[0][2].ax.size(), 0);
  EXPECT_EQ(spec.stage.max_terms[0][2].b, 0.0);
  EXPECT_EQ(spec.stage.max_terms[1][1].b, 0.25);
  EXPECT_EQ(spec.terminal.Q(0, 1), 1.0);
  EXPECT_EQ(spec.terminal.x_ref(0), 1.0);
  EXPECT_EQ(spec.terminal.l1_x(0), 1.0);
  ASSERT_EQ(spec.terminal.max_terms.size(), 1u);
  EXPECT_EQ(spec.terminal.max_terms[0][1].b, 0.1);
}

TEST(LinearProblemFormat, OptionalFieldsDefaultToAbsent) {
  const LinearProblemSpec spec =
      parse_linear_problem(R"({"horizon": 1, "x0": [0], "A": [[1]], "B": [[1, 2]]})");
  EXPECT_EQ(spec.horizon, 1);
  EXPECT_EQ(spec.control_dim(), 2);
  EXPECT_EQ(spec.c.size(), 0);
  EXPECT_EQ(spec.stage.Q.size(), 0);
  EXPECT_TRUE(spec.stage.max_terms.empty());
  EXPECT_EQ(spec.terminal.Q.size(), 0);
  EXPECT_TRUE(spec.validate().empty());
}

TEST(LinearProblemFormat, AcceptsTheFormatWord) {
  EXPECT_EQ(parse_linear_problem(document({{"format", "\"tron.linear.v1\""}})).horizon, 3);
}

TEST(LinearProblemFormat, RoundTripsExactly) {
  const LinearProblemSpec spec = parse_linear_problem(document());
  const std::string text = linear_problem_to_json(spec);
  const LinearProblemSpec back = parse_linear_problem(text);
  EXPECT_EQ(back.horizon, spec.horizon);
  EXPECT_EQ(back.x0, spec.x0);
  EXPECT_EQ(back.A, spec.A);
  EXPECT_EQ(back.B, spec.B);
  EXPECT_EQ(back.c, spec.c);
  EXPECT_EQ(back.stage.Q, spec.stage.Q);
  EXPECT_EQ(back.stage.R, spec.stage.R);
  EXPECT_EQ(back.stage.l1_x, spec.stage.l1_x);
  EXPECT_EQ(back.terminal.Q, spec.terminal.Q);
  ASSERT_EQ(back.stage.max_terms.size(), spec.stage.max_terms.size());
  EXPECT_EQ(back.stage.max_terms[0][1].au, spec.stage.max_terms[0][1].au);
  EXPECT_EQ(back.terminal.max_terms[0][1].b, spec.terminal.max_terms[0][1].b);
  // Writing again gives the same text: the writer is a fixed point of the reader.
  EXPECT_EQ(linear_problem_to_json(back), text);
}

TEST(LinearProblemFormat, RoundTripsArbitraryDoublesBitForBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  auto random = [&] { return std::ldexp(mantissa(rng), exponent(rng) / 4); };
  LinearProblemSpec spec;
  spec.horizon = 5;
  spec.x0 = Eigen::VectorXd::NullaryExpr(3, random);
  spec.A = Eigen::MatrixXd::NullaryExpr(3, 3, random);
  spec.B = Eigen::MatrixXd::NullaryExpr(3, 2, random);
  spec.c = Eigen::VectorXd::NullaryExpr(3, random);
  spec.stage.x_ref = Eigen::VectorXd::NullaryExpr(3, random);
  spec.stage.max_terms = {{AffinePiece{Eigen::VectorXd::NullaryExpr(3, random),
                                       Eigen::VectorXd::NullaryExpr(2, random), random()},
                           AffinePiece{Eigen::VectorXd(), Eigen::VectorXd(), random()}}};
  ASSERT_TRUE(spec.validate().empty()) << spec.validate();
  const LinearProblemSpec back = parse_linear_problem(linear_problem_to_json(spec));
  EXPECT_EQ(back.x0, spec.x0);
  EXPECT_EQ(back.A, spec.A);
  EXPECT_EQ(back.B, spec.B);
  EXPECT_EQ(back.c, spec.c);
  EXPECT_EQ(back.stage.x_ref, spec.stage.x_ref);
  EXPECT_EQ(back.stage.max_terms[0][0].ax, spec.stage.max_terms[0][0].ax);
  EXPECT_EQ(back.stage.max_terms[0][0].au, spec.stage.max_terms[0][0].au);
  EXPECT_EQ(back.stage.max_terms[0][0].b, spec.stage.max_terms[0][0].b);
  EXPECT_EQ(back.stage.max_terms[0][1].b, spec.stage.max_terms[0][1].b);
}

// ---- one test per rejection rule --------------------------------------------------------------

TEST(LinearProblemRejects, InvalidJsonWithLineAndColumn) {
  EXPECT_REJECTED("{\"horizon\": 3,\n \"x0\": [1, 2,]}", "invalid JSON: parse error at line 2");
  EXPECT_REJECTED("", "invalid JSON");
}

TEST(LinearProblemRejects, ADocumentThatIsNotAnObject) {
  EXPECT_REJECTED("[1, 2]", "(document): expected a JSON object, got an array");
}

TEST(LinearProblemRejects, MissingRequiredFields) {
  EXPECT_REJECTED(document({{"horizon", ""}}), "horizon: missing required field");
  EXPECT_REJECTED(document({{"x0", ""}}), "x0: missing required field");
  EXPECT_REJECTED(document({{"A", ""}}), "A: missing required field");
  EXPECT_REJECTED(document({{"B", ""}}), "B: missing required field");
}

TEST(LinearProblemRejects, HorizonBelowOne) {
  EXPECT_REJECTED(document({{"horizon", "0"}}), "horizon: expected an integer in [1, ");
  EXPECT_REJECTED(document({{"horizon", "-4"}}), "horizon: expected an integer in [1, ");
}

TEST(LinearProblemRejects, HorizonThatIsNotAnInteger) {
  EXPECT_REJECTED(document({{"horizon", "2.5"}}), "horizon: expected an integer >= 1, got 2.5");
  EXPECT_REJECTED(document({{"horizon", "\"3\""}}), "horizon: expected an integer >= 1, got a string");
  EXPECT_REJECTED(document({{"horizon", "100000000000"}}), "horizon: expected an integer in [1, ");
}

TEST(LinearProblemRejects, UnknownFieldsAtEveryLevel) {
  EXPECT_REJECTED(document({{"Horizon", "3"}}), "Horizon: unknown field");
  EXPECT_REJECTED(document({{"stage", R"({"Q": [[1, 0], [0, 1]], "q": [1, 2]})"}}),
                  "stage.q: unknown field");
  EXPECT_REJECTED(document({{"terminal", R"({"R": [[1]]})"}}), "terminal.R: unknown field");
  EXPECT_REJECTED(document({{"stage", R"({"max_terms": [[{"ax": [1, 0]}, {"c": 1}]]})"}}),
                  "stage.max_terms[0][1].c: unknown field");
}

TEST(LinearProblemRejects, DuplicateKeys) {
  EXPECT_REJECTED(document({{"stage", R"({"R": [[1]], "R": [[2]]})"}}), "stage.R: duplicate key");
}

TEST(LinearProblemRejects, AnUnsupportedFormatWord) {
  EXPECT_REJECTED(document({{"format", "\"tron.linear.v2\""}}), "format: unsupported format");
  EXPECT_REJECTED(document({{"format", "1"}}), "format: unsupported format");
}

TEST(LinearProblemRejects, AnEmptyState) {
  EXPECT_REJECTED(document({{"x0", "[]"}}), "x0: expected at least 1 number, got 0");
}

TEST(LinearProblemRejects, WrongSizesOfTheModel) {
  EXPECT_REJECTED(document({{"A", "[[1, 0.1]]"}}), "A: expected 2 rows, got 1");
  EXPECT_REJECTED(document({{"A", "[[1, 0.1], [0, 1, 2]]"}}), "A[1]: expected 2 numbers, got 3");
  EXPECT_REJECTED(document({{"B", "[[0.005], [0.1, 1]]"}}), "B[1]: expected 1 number, got 2");
  EXPECT_REJECTED(document({{"B", "[[], []]"}}), "B[0]: expected at least 1 number, got 0");
  EXPECT_REJECTED(document({{"c", "[1]"}}), "c: expected 2 numbers, got 1");
  EXPECT_REJECTED(document({{"A", "[1, 0]"}}), "A[0]: expected an array of numbers, got a number");
}

TEST(LinearProblemRejects, WrongSizesOfTheCosts) {
  EXPECT_REJECTED(document({{"stage", R"({"Q": [[1, 0, 0], [0, 1, 0]]})"}}),
                  "stage.Q[0]: expected 2 numbers, got 3");
  EXPECT_REJECTED(document({{"stage", R"({"R": [[1, 0], [0, 1]]})"}}),
                  "stage.R: expected 1 row, got 2");
  EXPECT_REJECTED(document({{"stage", R"({"x_ref": [1]})"}}), "stage.x_ref: expected 2 numbers, got 1");
  EXPECT_REJECTED(document({{"stage", R"({"u_ref": [1, 2]})"}}), "stage.u_ref: expected 1 number, got 2");
  EXPECT_REJECTED(document({{"stage", R"({"l1_u": []})"}}), "stage.l1_u: expected 1 number, got 0");
  EXPECT_REJECTED(document({{"terminal", R"({"x_ref": [1, 2, 3]})"}}),
                  "terminal.x_ref: expected 2 numbers, got 3");
}

TEST(LinearProblemRejects, WrongSizesOfPieces) {
  EXPECT_REJECTED(
      document({{"stage", R"({"max_terms": [[{"ax": [1, 0]}, {}], [{"ax": [1, 2, 3]}, {}]]})"}}),
      "stage.max_terms[1][0].ax: expected 2 numbers, got 3");
  EXPECT_REJECTED(document({{"stage", R"({"max_terms": [[{"au": [1, 2]}, {}]]})"}}),
                  "stage.max_terms[0][0].au: expected 1 number, got 2");
}

TEST(LinearProblemRejects, NumbersThatOverflowADouble) {
  EXPECT_REJECTED(document({{"x0", "[1, 1e400]"}}), "x0[1]: number 1e400 overflows a double");
  EXPECT_REJECTED(document({{"A", "[[1, 0.1], [-1e999, 1]]"}}), "A[1][0]: number -1e999 overflows");
  EXPECT_REJECTED(document({{"stage", R"({"max_terms": [[{"b": 1}, {"b": 2e308}]]})"}}),
                  "stage.max_terms[0][1].b: number 2e308 overflows a double");
}

TEST(LinearProblemRejects, StringsNullsAndBooleansWhereNumbersBelong) {
  EXPECT_REJECTED(document({{"A", R"([[1, "0.1"], [0, 1]])"}}),
                  "A[0][1]: expected a number, got a string");
  EXPECT_REJECTED(document({{"x0", "[null, 1]"}}), "x0[0]: expected a number, got null");
  EXPECT_REJECTED(document({{"c", "[true, 1]"}}), "c[0]: expected a number, got a boolean");
  EXPECT_REJECTED(document({{"stage", R"({"max_terms": [[{"b": "1"}, {}]]})"}}),
                  "stage.max_terms[0][0].b: expected a number, got a string");
  EXPECT_REJECTED(document({{"x0", "null"}}), "x0: expected an array of numbers, got null");
}

TEST(LinearProblemRejects, CostsThatAreNotObjects) {
  EXPECT_REJECTED(document({{"stage", "[1]"}}), "stage: expected an object, got an array");
  EXPECT_REJECTED(document({{"terminal", "null"}}), "terminal: expected an object, got null");
  EXPECT_REJECTED(document({{"stage", R"({"max_terms": [[1, 2]]})"}}),
                  "stage.max_terms[0][0]: expected an object, got a number");
  EXPECT_REJECTED(document({{"stage", R"({"max_terms": {}})"}}),
                  "stage.max_terms: expected an array of max-terms");
}

TEST(LinearProblemRejects, AMaxTermWithFewerThanTwoPieces) {
  EXPECT_REJECTED(document({{"stage", R"({"max_terms": [[{}, {}], [{"b": 1}]]})"}}),
                  "stage.max_terms[1]: a max-term needs at least 2 pieces, got 1");
  EXPECT_REJECTED(document({{"terminal", R"({"max_terms": [[]]})"}}),
                  "terminal.max_terms[0]: a max-term needs at least 2 pieces, got 0");
}

TEST(LinearProblemRejects, NegativeL1Weights) {
  EXPECT_REJECTED(document({{"stage", R"({"l1_u": [-0.5]})"}}),
                  "stage.l1_u[0]: L1 weight must be >= 0, got -0.5");
  EXPECT_REJECTED(document({{"stage", R"({"l1_x": [0, -1]})"}}),
                  "stage.l1_x[1]: L1 weight must be >= 0");
  EXPECT_REJECTED(document({{"terminal", R"({"l1_x": [-2, 0]})"}}),
                  "terminal.l1_x[0]: L1 weight must be >= 0");
}

TEST(LinearProblemRejects, ControlsInTerminalPieces) {
  EXPECT_REJECTED(document({{"terminal", R"({"max_terms": [[{"ax": [1, 0]}, {"au": [1]}]]})"}}),
                  "terminal.max_terms[0][1].au: not allowed in terminal pieces");
}

TEST(LinearProblemRejects, AsymmetricWeightMatrices) {
  EXPECT_REJECTED(document({{"stage", R"({"Q": [[1, 0.5], [0, 1]]})"}}),
                  "stage.Q: not symmetric (stage.Q[0][1] = 0.5 but stage.Q[1][0] = 0)");
  EXPECT_REJECTED(document({{"terminal", R"({"Q": [[1, 2], [3, 1]]})"}}), "terminal.Q: not symmetric");
}

TEST(LinearProblemRejects, IndefiniteWeightMatrices) {
  EXPECT_REJECTED(document({{"stage", R"({"Q": [[1, 2], [2, 1]]})"}}),
                  "stage.Q: not positive semidefinite (smallest eigenvalue -1");
  EXPECT_REJECTED(document({{"stage", R"({"R": [[-0.1]]})"}}), "stage.R: not positive semidefinite");
  EXPECT_REJECTED(document({{"terminal", R"({"Q": [[0, 0], [0, -1e-3]]})"}}),
                  "terminal.Q: not positive semidefinite");
  // Semidefinite is fine (a zero weight on a state).
  EXPECT_EQ(rejection(document({{"terminal", R"({"Q": [[0, 0], [0, 1]]})"}})), "<accepted>");
}

TEST(LinearProblemRejects, UnreadableFilesNamingThePath) {
  try {
    (void)read_linear_problem("/nonexistent/problem.json");
    FAIL() << "accepted a missing file";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/problem.json: cannot read file", 0), 0u)
        << e.what();
  }
}

TEST(LinearProblemRejects, FileMessagesArePrefixedByThePath) {
  const std::string path = std::string(TRON_BINARY_DIR) + "/io_test_bad_problem.json";
  {
    std::ofstream out(path);
    out << document({{"c", "[1, 2, 3]"}});
  }
  try {
    (void)read_linear_problem(path);
    FAIL() << "accepted a bad file";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), path + ": c: expected 2 numbers, got 3");
  }
  std::remove(path.c_str());
}

// validate() applies the same rules to specs built in code.
TEST(LinearProblemSpecValidate, NamesTheFieldOfSpecsBuiltInCode) {
  LinearProblemSpec spec = parse_linear_problem(document());
  EXPECT_EQ(spec.validate(), "");
  LinearProblemSpec bad = spec;
  bad.horizon = 0;
  EXPECT_EQ(bad.validate(), "horizon: expected an integer >= 1, got 0");
  bad = spec;
  bad.stage.max_terms[1][0].ax = Eigen::VectorXd::Ones(3);
  EXPECT_EQ(bad.validate(), "stage.max_terms[1][0].ax: expected 2 numbers, got 3");
  bad = spec;
  bad.A(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(bad.validate(), "A[1][1]: not a finite number");
  bad = spec;
  bad.B.resize(2, 0);
  EXPECT_EQ(bad.validate(), "B: expected at least 1 column, got 0");
  bad = spec;
  bad.terminal.max_terms[0][0].au = Eigen::VectorXd::Ones(1);
  EXPECT_EQ(bad.validate(), "terminal.max_terms[0][0].au: not allowed in terminal pieces (the "
                            "terminal cost depends on x only)");
  bad = spec;
  bad.stage.max_terms[0].resize(1);
  EXPECT_EQ(bad.validate(), "stage.max_terms[0]: a max-term needs at least 2 pieces, got 1");
  bad = spec;
  bad.stage.l1_u(0) = -1.0;
  EXPECT_EQ(bad.validate(), "stage.l1_u[0]: L1 weight must be >= 0, got -1");
}

}  // namespace
}  // namespace tron::io
