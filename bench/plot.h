// A log-log line plot written as PNG with cairo: the benchmark's picture of throughput against
// batch size.
#pragma once

#include <crowdik/error.h>

#include <string>
#include <utility>
#include <vector>

namespace crowdik::bench {

struct Series {
  std::string name;
  std::vector<std::pair<double, double>> points;  // (x, y), both > 0, in x order
};

// Writes the plot to `path` whole (crowdik/write_file.h); kIo naming the file and the reason
// when it cannot.
Error WriteLogLogPlot(const std::string& path, const std::string& title, const std::string& x_label,
                      const std::string& y_label, const std::vector<Series>& series);

}  // namespace crowdik::bench
