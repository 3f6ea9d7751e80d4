#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "vilog/conformance/report.h"
#include "vilog/conformance/source_fixture.h"
#include "vilog/source_plugin.h"

namespace vilog::conformance {

/// Makes a fresh, unconfigured source instance.
using SourceFactory = std::function<std::shared_ptr<SourcePlugin>()>;

/// What the source checks do.
///   fixture_given     the fixture came from the user: a source that cannot be opened with it
///                     FAILs (with the built-in fixture it is a SKIP asking for --fixture).
///   max_measurements  the stream is cut after this many (the check says so).
struct SourceCheckOptions {
  bool fixture_given = false;
  std::uint64_t max_measurements = 20'000'000;
};

/// The source checks, each stream read to its end:
///   source.open                 validateParameters + configure() + open() with the fixture;
///   source.streams              next() runs to the end without throwing and yields something;
///   source.stamps_non_decreasing every stamp >= the previous one (all sensors merged);
///   source.requested_sensors    every measurement's sensor is one the fixture asked for;
///   source.finite_values        no NaN or infinity in any numeric field (ground truth too);
///   source.end_of_stream        next() keeps returning false after the end;
///   source.reproducible         a second instance with the same input gives a bit-identical
///                               stream and ground truth (StreamDigest).
void checkSource(const SourceFactory& factory, const SourceFixture& fixture,
                 const SourceCheckOptions& options, Report& report);

}  // namespace vilog::conformance
