#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "vilog/conformance/export.h"

namespace vilog::conformance {

/// The verdict of one check: it passed, it found a problem, or it could not run (and why).
enum class Outcome { kPass, kFail, kSkip };

/// "PASS", "FAIL", "SKIP".
VILOG_CONFORMANCE_API const char* toString(Outcome outcome);

/// One named check and its verdict. `name` is dotted by area ("library.unload",
/// "parameters.out_of_range", "policy.deterministic"); `message` says what was checked or what
/// went wrong in one line; `details` lists the individual failing cases (one line each) when a
/// check covers many.
struct CheckResult {
  std::string name;
  Outcome outcome = Outcome::kPass;
  std::string message;
  std::vector<std::string> details;
};

/// The results of a conformance run, in the order the checks ran.
class VILOG_CONFORMANCE_API Report {
 public:
  /// Appends a result and returns it (so details can be added).
  CheckResult& add(std::string name, Outcome outcome, std::string message,
                   std::vector<std::string> details = {});
  CheckResult& pass(std::string name, std::string message);
  CheckResult& fail(std::string name, std::string message, std::vector<std::string> details = {});
  CheckResult& skip(std::string name, std::string message);
  /// Appends every result of `other`.
  void append(const Report& other);

  const std::vector<CheckResult>& results() const { return results_; }

  /// The result of the check of that name, or nullptr (the first one when it ran twice).
  const CheckResult* find(const std::string& name) const;
  /// The outcome of the check of that name; kSkip when it did not run.
  Outcome outcomeOf(const std::string& name) const;

  std::size_t count(Outcome outcome) const;
  /// No check failed (skipped checks do not count against it).
  bool allPassed() const { return count(Outcome::kFail) == 0; }

  /// The report as `vilog check-plugin` prints it: one line a check ("  PASS  name  message"),
  /// the details of failing checks indented below, and a summary line.
  std::string format() const;

 private:
  std::vector<CheckResult> results_;
};

}  // namespace vilog::conformance
