#include "output/topology_table.h"

#include <algorithm>
#include <set>

#include "output/csv_row.h"

namespace vilog::kernel {
namespace {

constexpr Modality kFixedColumns[] = {modality::kLidar, modality::kVisual, modality::kImu,
                                      modality::kGnss, modality::kPrior};

bool isFixed(Modality m) {
  return std::find(std::begin(kFixedColumns), std::end(kFixedColumns), m) !=
         std::end(kFixedColumns);
}

// Frames as "M:sensor@kf" joined with ';'.
std::string framesText(const std::vector<DegradedPair>& frames) {
  std::string text;
  for (const DegradedPair& pair : frames) {
    if (!text.empty()) text += ';';
    text += std::string(1, pair.modality) + ':' + pair.sensor + '@' + std::to_string(pair.keyframe);
  }
  return text;
}

int countOf(const std::map<Modality, int>& counts, Modality m) {
  const auto it = counts.find(m);
  return it == counts.end() ? 0 : it->second;
}

}  // namespace

TopologyTable::TopologyTable(const std::string& path) : file_(path) {}

void TopologyTable::writeHeader() {
  CsvRow header;
  header.text("window").text("newest_stamp").text("topology");
  for (const Modality m : columns_) {
    header.text(std::string(1, m) + "_before").text(std::string(1, m) + "_after");
  }
  header.text("other_factors").text("degraded").text("failed").text("degenerate");
  file_.append(header.line());
  header_written_ = true;
}

void TopologyTable::add(const WindowRecord& record) {
  if (!header_written_) {
    columns_.assign(std::begin(kFixedColumns), std::end(kFixedColumns));
    std::set<Modality> others;  // letter order
    for (const auto& [m, n] : record.factors_before) {
      if (!isFixed(m)) others.insert(m);
    }
    for (const auto& [m, n] : record.factors_after) {
      if (!isFixed(m)) others.insert(m);
    }
    columns_.insert(columns_.end(), others.begin(), others.end());
    writeHeader();
  }

  CsvRow row;
  row.integer(record.index).stamp(record.newest_stamp).text(record.topology);
  for (const Modality m : columns_) {
    row.integer(countOf(record.factors_before, m)).integer(countOf(record.factors_after, m));
  }

  std::set<Modality> extra_letters;
  for (const auto& [m, n] : record.factors_before) extra_letters.insert(m);
  for (const auto& [m, n] : record.factors_after) extra_letters.insert(m);
  std::string other;
  for (const Modality m : extra_letters) {
    if (std::find(columns_.begin(), columns_.end(), m) != columns_.end()) continue;
    if (!other.empty()) other += ';';
    other += std::string(1, m) + ':' + std::to_string(countOf(record.factors_before, m)) + '/' +
             std::to_string(countOf(record.factors_after, m));
  }

  const std::string degraded = framesText(record.degraded);
  std::string failed;
  for (const Modality m : record.failed) {
    if (!failed.empty()) failed += ';';
    failed += m;
  }
  row.text(other).text(degraded).text(failed).text(framesText(record.degenerate));
  file_.append(row.line());
}

void TopologyTable::close() {
  if (!header_written_) {
    columns_.assign(std::begin(kFixedColumns), std::end(kFixedColumns));
    writeHeader();
  }
  file_.close();
}

}  // namespace vilog::kernel
