#include "dataset_test_util.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>
#include <unistd.h>

namespace vilog::dataset::test {
namespace fs = std::filesystem;

ScratchDir::ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = "vilog_dataset_";
  name += info != nullptr ? std::string(info->test_suite_name()) + "_" + info->name() : "x";
  name += "_" + std::to_string(::getpid());
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  path_ = (fs::temp_directory_path() / name).string();
  fs::remove_all(path_);
  fs::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string ScratchDir::file(const std::string& name) const {
  return (fs::path(path_) / name).string();
}

std::uint64_t bitsOf(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

std::uint32_t bitsOf(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

const std::vector<double>& specialDoubles() {
  using L = std::numeric_limits<double>;
  static const std::vector<double> values = {0.0,
                                             -0.0,
                                             L::denorm_min(),
                                             -L::denorm_min(),
                                             L::min(),
                                             L::max(),
                                             L::lowest(),
                                             L::epsilon(),
                                             1e-300,
                                             -1e300,
                                             0.1,
                                             M_PI,
                                             1.0 / 3.0,
                                             9007199254740993.0,
                                             123456789.123456789,
                                             -2.2250738585072009e-308};
  return values;
}

double RandomValues::real() {
  const auto& specials = specialDoubles();
  if (special_ < specials.size()) return specials[special_++];
  while (true) {
    const std::uint64_t bits = rng_();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isfinite(v)) return v;
  }
}

float RandomValues::single() {
  while (true) {
    const std::uint32_t bits = static_cast<std::uint32_t>(rng_());
    float v;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isfinite(v)) return v;
  }
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

void replaceLine(const std::string& path, int number, const std::string& line) {
  std::istringstream in(readText(path));
  std::string out;
  std::string current;
  int n = 0;
  bool replaced = false;
  while (std::getline(in, current)) {
    ++n;
    out += (n == number ? line : current) + "\n";
    replaced = replaced || n == number;
  }
  ASSERT_TRUE(replaced) << path << " has no line " << number;
  writeText(path, out);
}

void replaceFirst(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = readText(path);
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << "'" << from << "' not in " << path << ":\n" << text;
  text.replace(at, from.size(), to);
  writeText(path, text);
}

}  // namespace vilog::dataset::test
