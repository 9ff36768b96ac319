// Readers for the published OCamCalib results in ../shared/data/ocamcalib (see its README for conventions).
#pragma once
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "vision/ocam_calibrate.hpp"

namespace gd::test {

inline std::string ocam_data_dir() { return std::string(GUIDEDOG_SOURCE_DIR) + "/../shared/data/ocamcalib"; }
inline bool have_ocam_data() { return std::filesystem::exists(ocam_data_dir() + "/reference/results_urban2015_ocamcalib.csv"); }

using CsvRow = std::map<std::string, std::string>;
inline std::vector<CsvRow> read_csv(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  auto chomp = [](std::string& l) { while (!l.empty() && (l.back() == '\r' || l.back() == '\n')) l.pop_back(); };
  std::getline(f, line);
  chomp(line);
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) head.push_back(c);
  }
  std::vector<CsvRow> rows;
  while (std::getline(f, line)) {
    chomp(line);
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string c;
    CsvRow r;
    for (std::size_t i = 0; i < head.size() && std::getline(ss, c, ','); ++i) r[head[i]] = c;
    rows.push_back(r);
  }
  return rows;
}

inline const CsvRow& result_row(const std::string& set, int test_case) {
  static const std::vector<CsvRow> rows = read_csv(ocam_data_dir() + "/reference/results_urban2015_ocamcalib.csv");
  for (const CsvRow& r : rows)
    if (r.at("dataset") == set && std::stoi(r.at("test_case")) == test_case) return r;
  throw std::runtime_error("no published result for " + set + " case " + std::to_string(test_case));
}

// The published model, in 0-based pixels.
inline vision::OcamModel published_model(const std::string& set, int test_case) {
  const CsvRow& r = result_row(set, test_case);
  vision::OcamModel m;
  m.degree = 4;
  static const char* const kNames[] = {"a0", "a1", "a2", "a3", "a4"};
  for (int k = 0; k <= 4; ++k) m.a[k] = std::stod(r.at(kNames[k]));
  m.center_row_px = std::stod(r.at("center_row")) - 1;
  m.center_col_px = std::stod(r.at("center_col")) - 1;
  m.c = std::stod(r.at("c"));
  m.d = std::stod(r.at("d"));
  m.e = std::stod(r.at("e"));
  m.width_px = std::stoi(r.at("width"));
  m.height_px = std::stoi(r.at("height"));
  return m;
}

// Reference corners as board views (0-based), in file order.
inline std::vector<vision::BoardView> reference_views(const std::string& set, bool subpixel) {
  std::string path = ocam_data_dir();
  path += "/reference/corners_";
  path += set;
  path += subpixel ? "_subpixel.csv" : "_pixel.csv";
  const auto rows = read_csv(path);
  std::vector<vision::BoardView> views;
  for (const CsvRow& r : rows) {
    if (views.empty() || views.back().name != r.at("image_file")) views.push_back({r.at("image_file"), {}, {}});
    views.back().board_mm.emplace_back(std::stod(r.at("board_X_mm")), std::stod(r.at("board_Y_mm")));
    views.back().pixel.emplace_back(std::stod(r.at("row_px_matlab1")) - 1, std::stod(r.at("col_px_matlab1")) - 1);
  }
  return views;
}

}  // namespace gd::test
