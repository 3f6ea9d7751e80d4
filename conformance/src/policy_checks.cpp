#include "vilog/conformance/policy_checks.h"

#include <algorithm>
#include <map>
#include <set>
#include <tuple>
#include <string>
#include <utility>
#include <vector>

#include "plugin_host/plugin_call.h"
#include "vilog/conformance/factor_set_generator.h"

namespace vilog::conformance {
namespace {

constexpr const char* kLabel = "policy under test";

std::string describeDecision(const PolicyDecision& d) {
  std::string text = "remove [";
  for (std::size_t i = 0; i < d.remove.size(); ++i) {
    if (i > 0) text += ", ";
    if (i == 8) {
      text += "... " + std::to_string(d.remove.size()) + " in all";
      break;
    }
    text += std::to_string(d.remove[i]);
  }
  text += "], " + std::to_string(d.degraded.size()) + " degraded pair(s)";
  return text;
}

bool identical(const PolicyDecision& a, const PolicyDecision& b) {
  return a.remove == b.remove && a.degraded == b.degraded;
}

// The decision as sets: sorted ids and pairs without duplicates.
PolicyDecision canonical(PolicyDecision d) {
  std::sort(d.remove.begin(), d.remove.end());
  d.remove.erase(std::unique(d.remove.begin(), d.remove.end()), d.remove.end());
  std::sort(d.degraded.begin(), d.degraded.end());
  d.degraded.erase(std::unique(d.degraded.begin(), d.degraded.end()), d.degraded.end());
  return d;
}

PolicyDecision decideOn(const std::shared_ptr<ElasticPolicy>& policy, const GeneratedWindow& w) {
  return kernel::callPlugin(kLabel, "decide()", [&] { return policy->decide(w.factors, w.window); });
}

std::string modalityText(Modality m) { return std::string(1, m); }

// The problems of one decision against its window: I/P removed, unknown ids, unknown pairs.
struct DecisionProblems {
  std::vector<std::string> imu_or_prior;
  std::vector<std::string> unknown_ids;
  std::vector<std::string> unknown_pairs;
};

void inspect(const GeneratedWindow& w, const PolicyDecision& d, const std::string& label,
             DecisionProblems& problems) {
  std::map<FactorId, Modality> modality_of;
  std::set<std::pair<Modality, KeyframeId>> pairs;
  std::set<std::tuple<Modality, KeyframeId, std::string>> frames;
  for (const FactorResidual& f : w.factors) {
    modality_of[f.id] = f.modality;
    pairs.insert({f.modality, f.keyframe});
    frames.insert({f.modality, f.keyframe, f.sensor});
  }
  for (FactorId id : d.remove) {
    const auto it = modality_of.find(id);
    if (it == modality_of.end()) {
      problems.unknown_ids.push_back(label + ": removes id " + std::to_string(id) +
                                     ", which is not a factor of the window");
    } else if (it->second == modality::kImu || it->second == modality::kPrior) {
      problems.imu_or_prior.push_back(label + ": removes factor " + std::to_string(id) +
                                      " of modality " + modalityText(it->second));
    }
  }
  for (const DegradedPair& pair : d.degraded) {
    const bool exists = pair.sensor.empty()
                            ? pairs.count({pair.modality, pair.keyframe}) != 0
                            : frames.count({pair.modality, pair.keyframe, pair.sensor}) != 0;
    if (!exists) {
      problems.unknown_pairs.push_back(
          label + ": declares (" + modalityText(pair.modality) + ", keyframe " +
          std::to_string(pair.keyframe) + (pair.sensor.empty() ? "" : ", sensor " + pair.sensor) +
          ") degraded, which has no factor in the window");
    }
  }
}

void reportList(const std::string& name, const std::vector<std::string>& problems,
                const std::string& pass_message, const std::string& fail_what, Report& report) {
  if (problems.empty()) {
    report.pass(name, pass_message);
  } else {
    report.fail(name, std::to_string(problems.size()) + " " + fail_what + "; first: " + problems[0],
                problems);
  }
}

}  // namespace

void checkPolicy(const PolicyFactory& factory, const PolicyCheckOptions& options, Report& report) {
  FactorSetOptions set_options;
  set_options.windows = options.windows;
  const std::vector<GeneratedWindow> windows = generateFactorWindows(options.seed, set_options);
  std::size_t factor_count = 0;
  for (const auto& w : windows) factor_count += w.factors.size();
  const std::string input_text = std::to_string(windows.size()) + " generated windows (" +
                                 std::to_string(factor_count) + " factors of I, P, V, L, G, seed " +
                                 std::to_string(options.seed) + ")";

  // First pass: instances A and B each see every window twice, C sees the shuffled windows
  // once, D the ordered ones once (C and D are compared: a stateful policy sees the same history).
  std::vector<PolicyDecision> a1, a2, b1, c, d;
  bool ran_through = false;
  try {
    const auto A = factory();
    const auto B = factory();
    const auto C = factory();
    const auto D = factory();
    for (std::size_t i = 0; i < windows.size(); ++i) {
      a1.push_back(decideOn(A, windows[i]));
      a2.push_back(decideOn(A, windows[i]));
      b1.push_back(decideOn(B, windows[i]));
      decideOn(B, windows[i]);
      c.push_back(decideOn(C, shuffled(windows[i], options.seed + i)));
      d.push_back(decideOn(D, windows[i]));
    }
    ran_through = true;
  } catch (const std::exception& e) {
    report.fail("policy.decides", std::string("decide() threw on ") + input_text + ": " + e.what());
    for (const char* name : {"policy.deterministic", "policy.order_independent",
                             "policy.keeps_imu_and_prior", "policy.removes_existing",
                             "policy.degraded_pairs_exist"}) {
      report.skip(name, "decide() did not run through");
    }
  }
  if (ran_through) {
    std::size_t removed = 0;
    std::size_t degraded = 0;
    for (const auto& x : a1) {
      removed += x.remove.size();
      degraded += x.degraded.size();
    }
    report.pass("policy.decides", "decide() ran on " + input_text + ": " + std::to_string(removed) +
                                      " removals, " + std::to_string(degraded) + " degraded pairs");

    std::vector<std::string> nondeterministic;
    std::vector<std::string> order_dependent;
    DecisionProblems problems;
    for (std::size_t i = 0; i < windows.size(); ++i) {
      const std::string label = "window " + std::to_string(i);
      if (!identical(a1[i], a2[i])) {
        nondeterministic.push_back(label + ", same instance twice: " + describeDecision(a1[i]) +
                                   " then " + describeDecision(a2[i]));
      }
      if (!identical(a1[i], b1[i])) {
        nondeterministic.push_back(label + ", two instances: " + describeDecision(a1[i]) + " vs " +
                                   describeDecision(b1[i]));
      }
      if (!identical(canonical(c[i]), canonical(d[i]))) {
        order_dependent.push_back(label + ": " + describeDecision(canonical(d[i])) +
                                  " in order, " + describeDecision(canonical(c[i])) + " shuffled");
      }
      inspect(windows[i], a1[i], label, problems);
      inspect(shuffled(windows[i], options.seed + i), c[i], label + " (shuffled)", problems);
    }
    reportList("policy.deterministic", nondeterministic,
               "the same window twice, and the same windows on two instances, give identical "
               "decisions",
               "differing decision(s)", report);
    reportList("policy.order_independent", order_dependent,
               "shuffling each window's factors gives the same removed ids and degraded pairs",
               "window(s) decided differently when shuffled", report);
    reportList("policy.keeps_imu_and_prior", problems.imu_or_prior,
               "no I or P factor removed (the inputs have I and P outliers)",
               "removal(s) of IMU or prior factors", report);
    reportList("policy.removes_existing", problems.unknown_ids,
               "every removed id is a factor of its window", "removal(s) of unknown ids", report);
    reportList("policy.degraded_pairs_exist", problems.unknown_pairs,
               "every degraded pair is a (modality, keyframe) of its window",
               "degraded pair(s) that are not in the window", report);
  }

  // Non-finite D values.
  const std::vector<GeneratedWindow> bad = withNonFiniteResiduals(windows, options.seed);
  try {
    const auto E = factory();
    DecisionProblems problems;
    for (std::size_t i = 0; i < bad.size(); ++i) {
      inspect(bad[i], decideOn(E, bad[i]), "window " + std::to_string(i), problems);
    }
    std::vector<std::string> all = problems.imu_or_prior;
    all.insert(all.end(), problems.unknown_ids.begin(), problems.unknown_ids.end());
    all.insert(all.end(), problems.unknown_pairs.begin(), problems.unknown_pairs.end());
    reportList("policy.non_finite_residuals", all,
               "with a fifth of the D values NaN or infinite: no exception, no I or P removal, "
               "only existing ids and pairs",
               "problem(s) with NaN / infinite D values", report);
  } catch (const std::exception& e) {
    report.fail("policy.non_finite_residuals",
                std::string("decide() threw on windows with NaN / infinite D values: ") + e.what());
  }

  try {
    const auto F = factory();
    const PolicyDecision empty = decideOn(F, GeneratedWindow{});
    if (empty.remove.empty() && empty.degraded.empty()) {
      report.pass("policy.empty_window", "an empty window: nothing removed, nothing degraded");
    } else {
      report.fail("policy.empty_window", "an empty window gives " + describeDecision(empty));
    }
  } catch (const std::exception& e) {
    report.fail("policy.empty_window", std::string("decide() threw on an empty window: ") + e.what());
  }
}

}  // namespace vilog::conformance
