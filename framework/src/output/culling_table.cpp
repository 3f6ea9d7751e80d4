#include "output/culling_table.h"

#include "output/csv_row.h"
#include "vilog/time.h"

namespace vilog::kernel {

CullingTable::CullingTable(const std::string& path) : file_(path) {
  CsvRow header;
  header.text("window").text("factor").text("sensor").text("modality").text("keyframe");
  header.text("keyframe_stamp").text("d2").text("dim").text("frame_degraded").text("blocks");
  file_.append(header.line());
}

void CullingTable::add(const WindowRecord& record) {
  for (const CulledFactor& c : record.culled) {
    CsvRow row;
    row.integer(record.index).integer(static_cast<std::int64_t>(c.id)).text(c.sensor);
    row.text(std::string(1, c.modality));
    if (c.keyframe == kNoKeyframe) {
      row.empty().empty();
    } else {
      row.integer(static_cast<std::int64_t>(c.keyframe)).stamp(c.stamp);
    }
    row.real(c.d2).integer(c.dim).integer(c.frame_degraded ? 1 : 0);
    std::string blocks;
    for (const auto& [name, anchor_stamp] : c.blocks) {
      if (!blocks.empty()) blocks += ' ';
      blocks += name;
      if (anchor_stamp) blocks += '@' + formatSeconds(*anchor_stamp);
    }
    row.text(blocks);
    file_.append(row.line());
  }
}

}  // namespace vilog::kernel
