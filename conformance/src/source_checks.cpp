#include "vilog/conformance/source_checks.h"

#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "plugin_host/plugin_call.h"
#include "silent_logger.h"
#include "vilog/conformance/stream_digest.h"
#include "vilog/errors.h"
#include "vilog/parameters.h"

namespace vilog::conformance {
namespace {

constexpr const char* kLabel = "source under test";
constexpr const char* kStreamChecks[] = {
    "source.streams",      "source.stamps_non_decreasing", "source.requested_sensors",
    "source.finite_values", "source.end_of_stream",        "source.reproducible"};

// One full read of a stream and what was seen on the way.
struct StreamRun {
  std::uint64_t count = 0;
  StreamDigest digest;
  std::map<std::string, std::uint64_t> per_sensor;  // sorted: deterministic message
  std::vector<std::string> disorder;
  std::vector<std::string> unrequested;
  std::vector<std::string> non_finite;
  std::string error;        // what next() threw, if it did
  bool truncated = false;   // cut at max_measurements
  bool end_stable = true;   // next() stays false after the end
  std::uint64_t ground_truth = 0;
};

constexpr std::size_t kMaxListed = 20;

void note(std::vector<std::string>& list, const std::string& text) {
  if (list.size() < kMaxListed) list.push_back(text);
}

std::shared_ptr<SourcePlugin> openSource(const SourceFactory& factory, const SourceFixture& fixture) {
  const std::shared_ptr<SourcePlugin> source = factory();
  const ParamSchema schema = kernel::callPlugin(kLabel, "parameters()", [&] { return source->parameters(); });
  const YAML::Node params = validateParameters(fixture.params, schema, "source");
  const PluginContext context{"source", "source", fixture.config_dir, &SilentLogger::instance()};
  kernel::callPlugin(kLabel, "configure()", [&] { source->configure(params, context); });
  SourceContext open_context;
  open_context.sensors = fixture.sensors;
  open_context.config_dir = fixture.config_dir;
  open_context.log = &SilentLogger::instance();
  kernel::callPlugin(kLabel, "open()", [&] { source->open(open_context); });
  return source;
}

StreamRun readAll(const std::shared_ptr<SourcePlugin>& source, const SourceFixture& fixture,
                  std::uint64_t max_measurements) {
  StreamRun run;
  std::set<std::string> requested;
  for (const SensorRequest& s : fixture.sensors) requested.insert(s.name);
  std::uint64_t disorder_count = 0;
  std::uint64_t unrequested_count = 0;
  std::uint64_t non_finite_count = 0;
  bool has_previous = false;
  Timestamp previous = 0;
  try {
    Measurement m;
    while (kernel::callPlugin(kLabel, "next()", [&] { return source->next(m); })) {
      ++run.count;
      run.digest.add(m);
      ++run.per_sensor[m.sensor];
      const Timestamp stamp = stampOf(m.data);
      const std::string where = "measurement " + std::to_string(run.count) + " (" + m.sensor +
                                ", " + payloadName(m.data) + ", stamp " + formatSeconds(stamp) + ")";
      if (has_previous && stamp < previous) {
        ++disorder_count;
        note(run.disorder, where + " comes after stamp " + formatSeconds(previous));
      }
      has_previous = true;
      previous = stamp;
      if (requested.count(m.sensor) == 0) {
        ++unrequested_count;
        note(run.unrequested, where + ": sensor '" + m.sensor + "' was not asked for");
      }
      if (auto field = nonFiniteField(m.data)) {
        ++non_finite_count;
        note(run.non_finite, where + ": " + *field + " is not finite");
      }
      if (run.count >= max_measurements) {
        run.truncated = true;
        break;
      }
    }
    if (!run.truncated) {
      for (int i = 0; i < 2; ++i) {
        if (kernel::callPlugin(kLabel, "next()", [&] { return source->next(m); })) run.end_stable = false;
      }
    }
    if (kernel::callPlugin(kLabel, "hasGroundTruth()", [&] { return source->hasGroundTruth(); })) {
      const std::vector<GroundTruthPose> truth =
          kernel::callPlugin(kLabel, "groundTruth()", [&] { return source->groundTruth(); });
      run.ground_truth = truth.size();
      for (std::size_t i = 0; i < truth.size(); ++i) {
        run.digest.add(truth[i]);
        if (auto field = nonFiniteField(truth[i])) {
          ++non_finite_count;
          note(run.non_finite, "ground-truth pose " + std::to_string(i) + " (stamp " +
                                   formatSeconds(truth[i].stamp) + "): " + *field + " is not finite");
        }
      }
    }
  } catch (const std::exception& e) {
    run.error = "after " + std::to_string(run.count) + " measurement(s): " + e.what();
  }
  if (disorder_count > run.disorder.size()) {
    run.disorder.push_back("... " + std::to_string(disorder_count) + " in all");
  }
  if (unrequested_count > run.unrequested.size()) {
    run.unrequested.push_back("... " + std::to_string(unrequested_count) + " in all");
  }
  if (non_finite_count > run.non_finite.size()) {
    run.non_finite.push_back("... " + std::to_string(non_finite_count) + " in all");
  }
  return run;
}

std::string sensorList(const SourceFixture& fixture) {
  std::string text;
  for (const SensorRequest& s : fixture.sensors) {
    text += (text.empty() ? "" : ", ") + s.name + " (" + s.plugin + ")";
  }
  return text.empty() ? std::string("no sensors") : text;
}

void listCheck(const std::string& name, const std::vector<std::string>& problems,
               const std::string& pass_message, const std::string& fail_what, Report& report) {
  if (problems.empty()) {
    report.pass(name, pass_message);
  } else {
    report.fail(name, fail_what + "; first: " + problems[0], problems);
  }
}

}  // namespace

void checkSource(const SourceFactory& factory, const SourceFixture& fixture,
                 const SourceCheckOptions& options, Report& report) {
  std::shared_ptr<SourcePlugin> first;
  try {
    first = openSource(factory, fixture);
  } catch (const std::exception& e) {
    if (options.fixture_given) {
      report.fail("source.open", "cannot be opened with " + fixture.origin + ": " + e.what());
    } else {
      report.skip("source.open", "cannot be opened without a fixture (" + std::string(e.what()) +
                                     "); pass --fixture YAML with `source:` and `sensors:`");
    }
    for (const char* name : kStreamChecks) report.skip(name, "the source was not opened");
    return;
  }
  report.pass("source.open", "configured and opened with " + fixture.origin + ": " + sensorList(fixture));

  const StreamRun run = readAll(first, fixture, options.max_measurements);
  first.reset();
  std::string counts;
  for (const auto& [sensor, n] : run.per_sensor) {
    counts += (counts.empty() ? "" : ", ") + sensor + " " + std::to_string(n);
  }
  if (!run.error.empty()) {
    report.fail("source.streams", "reading the stream threw " + run.error);
  } else if (run.count == 0) {
    report.fail("source.streams", "the stream is empty for " + sensorList(fixture));
  } else {
    report.pass("source.streams", std::to_string(run.count) + " measurements (" + counts + ")" +
                                      (run.ground_truth > 0 ? ", " + std::to_string(run.ground_truth) +
                                                                  " ground-truth poses"
                                                            : std::string()) +
                                      (run.truncated ? ", cut at the limit" : ""));
  }
  listCheck("source.stamps_non_decreasing", run.disorder, "every stamp >= the previous one",
            "stamps go back", report);
  listCheck("source.requested_sensors", run.unrequested,
            "every measurement belongs to a requested sensor", "measurements of sensors not asked for",
            report);
  listCheck("source.finite_values", run.non_finite,
            "no NaN or infinity in any numeric field (measurements and ground truth)",
            "non-finite values", report);
  if (run.truncated) {
    report.skip("source.end_of_stream", "the stream was cut at the measurement limit");
  } else if (!run.error.empty()) {
    report.skip("source.end_of_stream", "the stream did not reach its end");
  } else if (run.end_stable) {
    report.pass("source.end_of_stream", "next() keeps returning false after the end");
  } else {
    report.fail("source.end_of_stream", "next() returned a measurement again after it returned false");
  }

  try {
    const std::shared_ptr<SourcePlugin> second = openSource(factory, fixture);
    const StreamRun again = readAll(second, fixture, options.max_measurements);
    std::ostringstream hashes;
    hashes << std::hex << run.digest.value() << " and " << again.digest.value();
    if (!again.error.empty()) {
      report.fail("source.reproducible", "the second instance threw " + again.error);
    } else if (again.count == run.count && again.digest.value() == run.digest.value()) {
      report.pass("source.reproducible", "two instances, same input: bit-identical streams (" +
                                             std::to_string(run.digest.count()) + " items, FNV-1a " +
                                             hashes.str().substr(0, hashes.str().find(' ')) + ")");
    } else {
      report.fail("source.reproducible",
                  "two instances with the same input differ: " + std::to_string(run.count) +
                      " and " + std::to_string(again.count) + " measurements, digests " + hashes.str());
    }
  } catch (const std::exception& e) {
    report.fail("source.reproducible", std::string("a second instance cannot be opened: ") + e.what());
  }
}

}  // namespace vilog::conformance
