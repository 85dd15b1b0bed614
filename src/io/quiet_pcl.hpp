#pragma once
// PCL prints its own errors (pcl::console) before we throw ours, and the library never prints.
// PCL's verbosity is one setting for the whole process, so it is lowered only while our
// readers run and then put back as it was: the first of concurrent readers lowers it, the
// last one restores it (the program's own setting is never lost).

namespace skelgraph::io_detail {

class QuietPcl {
 public:
  QuietPcl();
  ~QuietPcl();
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;
};

}  // namespace skelgraph::io_detail
