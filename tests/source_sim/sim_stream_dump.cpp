// Writes the byte serialisation of a short simulated stream (all four sensors) to a file:
//   sim_stream_dump OUT_FILE SEED [DURATION_S [EXTRA_KEYS]]
// The determinism test runs it twice, as two processes, and compares the sha256 of the files.
// EXTRA_KEYS: more source keys as flow YAML without braces ("faults: {camera: {...}}").
#include <cstdlib>
#include <fstream>
#include <iostream>

#include "sim_source.h"
#include "stream_bytes.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: sim_stream_dump OUT_FILE SEED [DURATION_S [EXTRA_KEYS]]\n";
    return 2;
  }
  vilog::sim::SimSource source;
  YAML::Node params = YAML::Load(std::string("{scenario: urban, seed: ") + argv[2] +
                                 ", duration_s: " + (argc > 3 ? argv[3] : "32") + ", lidar: {columns: 256}" +
                                 (argc > 4 ? std::string(", ") + argv[4] : std::string()) + "}");
  source.configure(params, vilog::PluginContext{"source", "source", "", nullptr});
  vilog::SourceContext context;
  for (const auto& [name, plugin] : {std::pair{"imu0", "imu"}, {"cam0", "camera"}, {"lidar0", "lidar"}, {"gnss0", "gnss"}}) {
    context.sensors.push_back(vilog::SensorRequest{name, plugin, "", YAML::Node()});
  }
  source.open(context);
  std::string bytes;
  vilog::Measurement m;
  while (source.next(m)) vilog::sim::test::appendBytes(m, bytes);
  std::ofstream(argv[1], std::ios::binary) << bytes;
  return 0;
}
