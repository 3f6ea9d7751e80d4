#include "eval/trajectory.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "vilog/errors.h"

namespace vilog::eval {
namespace {

/// Where a reader is: "name:line".
struct Location {
  const std::string& name;
  int line = 0;
  std::string str() const { return name + ":" + std::to_string(line); }
};

[[noreturn]] void fail(const Location& at, const std::string& what) {
  throw InputError(at.str() + ": " + what);
}

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n\v\f";
  const auto begin = s.find_first_not_of(ws);
  if (begin == std::string::npos) return {};
  const auto end = s.find_last_not_of(ws);
  return s.substr(begin, end - begin + 1);
}

std::vector<std::string> splitWhitespace(const std::string& line) {
  std::vector<std::string> tokens;
  std::istringstream in(line);
  std::string token;
  while (in >> token) tokens.push_back(token);
  return tokens;
}

std::vector<std::string> splitCommas(const std::string& line) {
  std::vector<std::string> tokens;
  std::string::size_type begin = 0;
  while (true) {
    const auto comma = line.find(',', begin);
    tokens.push_back(trim(line.substr(begin, comma == std::string::npos ? std::string::npos
                                                                          : comma - begin)));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return tokens;
}

/// A finite double from the whole token (locale independent); fails with the field's number.
double parseNumber(const std::string& token, int field, const Location& at) {
  const char* begin = token.data();
  const char* end = token.data() + token.size();
  if (begin != end && *begin == '+') ++begin;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end || token.empty()) {
    fail(at, "field " + std::to_string(field) + " ('" + token + "') is not a number");
  }
  if (!std::isfinite(value)) {
    fail(at, "field " + std::to_string(field) + " ('" + token + "') is not a finite number");
  }
  return value;
}

/// Reads lines, skipping blank ones and `#` comments; calls `parse(tokens, location)` on the rest.
template <typename Split, typename Parse>
void forEachDataLine(std::istream& in, const std::string& name, Split split, Parse parse) {
  Location at{name};
  std::string line;
  while (std::getline(in, line)) {
    ++at.line;
    const std::string content = trim(line);
    if (content.empty() || content.front() == '#') continue;
    parse(split(content), at);
  }
  if (in.bad()) throw InputError(name + ": read error after line " + std::to_string(at.line));
}

void appendChecked(Trajectory& trajectory, const StampedPose& pose, const Location& at,
                   int& previous_line) {
  // Equal stamps are kept (evo keeps them, and its own test data has some: fr2/desk ground
  // truth, EuRoC V1_02 estimate); a stamp before the previous one is an error.
  if (!trajectory.empty() && pose.t < trajectory.back().t) {
    fail(at, "stamp " + formatSeconds(pose.t) + " s goes back in time (line " +
                 std::to_string(previous_line) + " has " + formatSeconds(trajectory.back().t) +
                 " s)");
  }
  trajectory.push_back(pose);
  previous_line = at.line;
}

Eigen::Quaterniond normalisedQuaternion(double w, double x, double y, double z,
                                        const Location& at) {
  Eigen::Quaterniond q(w, x, y, z);
  const double norm = q.norm();
  if (!(norm > 1e-12)) fail(at, "the quaternion is zero");
  q.coeffs() /= norm;
  return q;
}

std::ifstream openOrThrow(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open trajectory file '" + path + "'");
  return in;
}

void requireNonEmpty(const Trajectory& trajectory, const std::string& name) {
  if (trajectory.empty()) throw InputError(name + ": no poses in the file");
}

}  // namespace

Eigen::Matrix4d poseMatrix(const Pose& T) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = T.q.normalized().toRotationMatrix();
  M.topRightCorner<3, 1>() = T.p;
  return M;
}

PoseMatrices toPoseMatrices(const Trajectory& trajectory) {
  PoseMatrices poses;
  poses.reserve(trajectory.size());
  for (const StampedPose& pose : trajectory) poses.push_back(poseMatrix(pose.T_w_b));
  return poses;
}

TrajectoryFormat parseTrajectoryFormat(const std::string& name) {
  if (name == "tum") return TrajectoryFormat::kTum;
  if (name == "kitti") return TrajectoryFormat::kKitti;
  if (name == "euroc") return TrajectoryFormat::kEuroc;
  throw std::invalid_argument("unknown trajectory format '" + name +
                              "' (expected tum, kitti or euroc)");
}

std::string formatName(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kTum: return "tum";
    case TrajectoryFormat::kKitti: return "kitti";
    case TrajectoryFormat::kEuroc: return "euroc";
  }
  return "?";
}

Timestamp parseStampSeconds(const std::string& text) {
  // Split "[sign]mantissa[e|E exponent]" and move the decimal point textually, so that the exact
  // parser (vilog::parseSeconds) sees plain decimal notation.
  const auto e = text.find_first_of("eE");
  if (e == std::string::npos) return parseSeconds(text);
  const std::string mantissa = text.substr(0, e);
  const std::string exponent_text = text.substr(e + 1);
  int exponent = 0;
  {
    const char* begin = exponent_text.data();
    const char* end = begin + exponent_text.size();
    if (begin != end && *begin == '+') ++begin;
    const auto [ptr, ec] = std::from_chars(begin, end, exponent);
    if (ec != std::errc() || ptr != end || begin == end || exponent < -40 || exponent > 40) {
      throw std::invalid_argument("'" + text + "' is not a time stamp in seconds");
    }
  }
  std::string sign;
  std::string body = mantissa;
  if (!body.empty() && (body.front() == '-' || body.front() == '+')) {
    if (body.front() == '-') sign = "-";
    body.erase(0, 1);
  }
  const auto point = body.find('.');
  std::string digits = body;
  long integer_digits = static_cast<long>(body.size());
  if (point != std::string::npos) {
    digits.erase(point, 1);
    integer_digits = static_cast<long>(point);
  }
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) {
    throw std::invalid_argument("'" + text + "' is not a time stamp in seconds");
  }
  const long new_point = integer_digits + exponent;
  std::string plain;
  if (new_point <= 0) {
    plain = "0." + std::string(static_cast<size_t>(-new_point), '0') + digits;
  } else if (new_point >= static_cast<long>(digits.size())) {
    plain = digits + std::string(static_cast<size_t>(new_point) - digits.size(), '0');
  } else {
    plain = digits.substr(0, static_cast<size_t>(new_point)) + "." +
            digits.substr(static_cast<size_t>(new_point));
  }
  return parseSeconds(sign + plain);
}

Trajectory readTumTrajectory(std::istream& in, const std::string& name) {
  Trajectory trajectory;
  int previous_line = 0;
  forEachDataLine(in, name, splitWhitespace, [&](const std::vector<std::string>& f,
                                                 const Location& at) {
    if (f.size() != 8) {
      fail(at, "expected 8 numbers 't x y z qx qy qz qw', found " + std::to_string(f.size()));
    }
    StampedPose pose;
    try {
      pose.t = parseStampSeconds(f[0]);
    } catch (const std::invalid_argument&) {
      fail(at, "field 1 ('" + f[0] + "') is not a time stamp in seconds");
    }
    double v[7];
    for (int i = 0; i < 7; ++i) v[i] = parseNumber(f[i + 1], i + 2, at);
    pose.T_w_b.p = Eigen::Vector3d(v[0], v[1], v[2]);
    pose.T_w_b.q = normalisedQuaternion(v[6], v[3], v[4], v[5], at);
    appendChecked(trajectory, pose, at, previous_line);
  });
  requireNonEmpty(trajectory, name);
  return trajectory;
}

PoseMatrices readKittiPoseMatrices(std::istream& in, const std::string& name) {
  PoseMatrices poses;
  forEachDataLine(in, name, splitWhitespace, [&](const std::vector<std::string>& f,
                                                 const Location& at) {
    if (f.size() != 12) {
      fail(at, "expected 12 numbers (row-major 3x4 [R|p]), found " + std::to_string(f.size()));
    }
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 12; ++i) T(i / 4, i % 4) = parseNumber(f[i], i + 1, at);
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    // A loose sanity check (KITTI files carry ~7 digits); the matrix itself is kept as written.
    if (!(std::abs(R.determinant() - 1.0) <= 1e-3) ||
        !((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-3)) {
      fail(at, "the 3x3 part is not a rotation matrix (|R^T R - I| or |det R - 1| > 1e-3)");
    }
    poses.push_back(T);
  });
  if (poses.empty()) throw InputError(name + ": no poses in the file");
  return poses;
}

Trajectory kittiTrajectory(const PoseMatrices& poses) {
  Trajectory trajectory;
  trajectory.reserve(poses.size());
  for (const Eigen::Matrix4d& T : poses) {
    StampedPose pose;
    pose.t = static_cast<Timestamp>(trajectory.size()) * 1'000'000'000;
    pose.T_w_b.p = T.topRightCorner<3, 1>();
    pose.T_w_b.q = Eigen::Quaterniond(Eigen::Matrix3d(T.topLeftCorner<3, 3>())).normalized();
    trajectory.push_back(pose);
  }
  return trajectory;
}

Trajectory readKittiTrajectory(std::istream& in, const std::string& name) {
  return kittiTrajectory(readKittiPoseMatrices(in, name));
}

Trajectory readEurocGroundTruth(std::istream& in, const std::string& name) {
  Trajectory trajectory;
  int previous_line = 0;
  forEachDataLine(in, name, splitCommas, [&](const std::vector<std::string>& f,
                                             const Location& at) {
    if (f.size() < 8) {
      fail(at, "expected at least 8 comma-separated values 't[ns], px, py, pz, qw, qx, qy, qz', "
               "found " + std::to_string(f.size()));
    }
    StampedPose pose;
    const char* begin = f[0].data();
    const char* end = begin + f[0].size();
    const auto [ptr, ec] = std::from_chars(begin, end, pose.t);
    if (ec != std::errc() || ptr != end || begin == end) {
      fail(at, "field 1 ('" + f[0] + "') is not a time stamp in integer nanoseconds");
    }
    double v[7];
    for (int i = 0; i < 7; ++i) v[i] = parseNumber(f[i + 1], i + 2, at);
    pose.T_w_b.p = Eigen::Vector3d(v[0], v[1], v[2]);
    pose.T_w_b.q = normalisedQuaternion(v[3], v[4], v[5], v[6], at);
    appendChecked(trajectory, pose, at, previous_line);
  });
  requireNonEmpty(trajectory, name);
  return trajectory;
}

Trajectory readTumTrajectory(const std::string& path) {
  auto in = openOrThrow(path);
  return readTumTrajectory(in, path);
}

Trajectory readKittiTrajectory(const std::string& path) {
  auto in = openOrThrow(path);
  return readKittiTrajectory(in, path);
}

PoseMatrices readKittiPoseMatrices(const std::string& path) {
  auto in = openOrThrow(path);
  return readKittiPoseMatrices(in, path);
}

Trajectory readEurocGroundTruth(const std::string& path) {
  auto in = openOrThrow(path);
  return readEurocGroundTruth(in, path);
}

Trajectory readTrajectory(const std::string& path, TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kTum: return readTumTrajectory(path);
    case TrajectoryFormat::kKitti: return readKittiTrajectory(path);
    case TrajectoryFormat::kEuroc: return readEurocGroundTruth(path);
  }
  throw std::invalid_argument("unknown trajectory format");
}

void writeTumTrajectory(const Trajectory& trajectory, std::ostream& out) {
  char buffer[256];
  for (const StampedPose& pose : trajectory) {
    const Eigen::Vector3d& p = pose.T_w_b.p;
    const Eigen::Quaterniond& q = pose.T_w_b.q;
    std::snprintf(buffer, sizeof(buffer), " %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", p.x(), p.y(),
                  p.z(), q.x(), q.y(), q.z(), q.w());
    out << formatSeconds(pose.t) << buffer;
  }
}

void writeTumTrajectory(const Trajectory& trajectory, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError("cannot open '" + path + "' for writing");
  writeTumTrajectory(trajectory, out);
  out.flush();
  if (!out) throw InputError("error writing '" + path + "'");
}

}  // namespace vilog::eval
