#include "plan/attachment.hpp"

#include <algorithm>

namespace skelgraph::plan {

Attacher::Attacher(const VertexIndex& index, const std::vector<std::uint32_t>& component,
                   SegmentChecker& checker, double margin)
    : index_(&index), component_(&component), checker_(&checker), margin_(margin) {}

void Attacher::reset(const Vec3& point) {
  point_ = point;
  widened_ = false;
  index_->nearest(point_, kFirstCandidates, ids_, squared_distances_);
  seen_.assign(ids_.size(), Seen::Unknown);
}

void Attacher::widen() {
  widened_ = true;
  old_ids_ = ids_;
  old_seen_ = seen_;
  index_->nearest(point_, kMaxCandidates, ids_, squared_distances_);
  seen_.assign(ids_.size(), Seen::Unknown);
  // Keep what the first round learnt (ties may have reordered the candidates).
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    const auto it = std::find(old_ids_.begin(), old_ids_.end(), ids_[i]);
    if (it != old_ids_.end()) seen_[i] = old_seen_[std::size_t(it - old_ids_.begin())];
  }
}

std::optional<std::uint32_t> Attacher::find(std::uint32_t component) {
  for (std::size_t i = 0;; ++i) {
    if (i == ids_.size()) {
      if (widened_ || ids_.size() < kFirstCandidates) return std::nullopt;
      widen();
      i = 0;
      if (ids_.empty()) return std::nullopt;
    }
    const std::uint32_t id = ids_[i];
    if (component != kAnyComponent && (*component_)[id] != component) continue;
    if (seen_[i] == Seen::Unknown) {
      const bool clear = checker_->segmentClear(point_, index_->positions()[id], margin_);
      seen_[i] = clear ? Seen::Visible : Seen::Blocked;
    }
    if (seen_[i] == Seen::Visible) return id;
  }
}

}  // namespace skelgraph::plan
