#include "io/quiet_pcl.hpp"

#include <pcl/console/print.h>

#include <mutex>

namespace skelgraph::io_detail {

namespace {

struct QuietState {
  std::mutex mutex;
  int readers = 0;  ///< QuietPcl objects alive
  pcl::console::VERBOSITY_LEVEL saved = pcl::console::L_INFO;
};

QuietState& state() {
  static QuietState s;
  return s;
}

}  // namespace

QuietPcl::QuietPcl() {
  QuietState& s = state();
  const std::lock_guard<std::mutex> lock(s.mutex);
  if (s.readers++ == 0) {
    s.saved = pcl::console::getVerbosityLevel();
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
}

QuietPcl::~QuietPcl() {
  QuietState& s = state();
  const std::lock_guard<std::mutex> lock(s.mutex);
  if (--s.readers == 0) pcl::console::setVerbosityLevel(s.saved);
}

}  // namespace skelgraph::io_detail
