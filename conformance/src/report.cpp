#include "vilog/conformance/report.h"

#include <algorithm>
#include <sstream>
#include <utility>

namespace vilog::conformance {

const char* toString(Outcome outcome) {
  switch (outcome) {
    case Outcome::kPass: return "PASS";
    case Outcome::kFail: return "FAIL";
    case Outcome::kSkip: return "SKIP";
  }
  return "?";
}

CheckResult& Report::add(std::string name, Outcome outcome, std::string message,
                         std::vector<std::string> details) {
  results_.push_back(CheckResult{std::move(name), outcome, std::move(message), std::move(details)});
  return results_.back();
}

CheckResult& Report::pass(std::string name, std::string message) {
  return add(std::move(name), Outcome::kPass, std::move(message));
}

CheckResult& Report::fail(std::string name, std::string message, std::vector<std::string> details) {
  return add(std::move(name), Outcome::kFail, std::move(message), std::move(details));
}

CheckResult& Report::skip(std::string name, std::string message) {
  return add(std::move(name), Outcome::kSkip, std::move(message));
}

void Report::append(const Report& other) {
  results_.insert(results_.end(), other.results_.begin(), other.results_.end());
}

const CheckResult* Report::find(const std::string& name) const {
  for (const CheckResult& result : results_) {
    if (result.name == name) return &result;
  }
  return nullptr;
}

Outcome Report::outcomeOf(const std::string& name) const {
  const CheckResult* result = find(name);
  return result != nullptr ? result->outcome : Outcome::kSkip;
}

std::size_t Report::count(Outcome outcome) const {
  return static_cast<std::size_t>(std::count_if(
      results_.begin(), results_.end(),
      [outcome](const CheckResult& r) { return r.outcome == outcome; }));
}

std::string Report::format() const {
  std::size_t width = 0;
  for (const CheckResult& r : results_) width = std::max(width, r.name.size());
  std::ostringstream out;
  for (const CheckResult& r : results_) {
    out << "  " << toString(r.outcome) << "  " << r.name << std::string(width - r.name.size(), ' ')
        << "  " << r.message << '\n';
    if (r.outcome == Outcome::kFail) {
      for (const std::string& line : r.details) out << "          - " << line << '\n';
    }
  }
  out << results_.size() << " checks: " << count(Outcome::kPass) << " passed, "
      << count(Outcome::kFail) << " failed, " << count(Outcome::kSkip) << " skipped\n";
  return out.str();
}

}  // namespace vilog::conformance
