// Configuration readers (see perception_params.h).
#include "guidance/intoptoa/perception/perception_params.h"

namespace ofn::perception {

using core::Dim;
using core::Range;

GridParams parse_grid_params(core::Section& s) {
  GridParams p;
  p.cells = static_cast<int>(s.integer("cells", p.cells, 4, 2000, "cells per side of the grid"));
  p.cell_size = s.number("cell_size", p.cell_size, Dim::kLength, Range::positive(),
                         "grid unit distance delta_r");
  p.behind_fraction =
      s.number("behind_fraction", p.behind_fraction, Dim::kFraction, Range{0.0, 1.0, false, true},
               "part of the grid behind the vehicle along the leg");
  p.safety_margin = s.number("safety_margin", p.safety_margin, Dim::kLength, Range::non_negative(),
                             "horizontal safety boundary around each hit");
  p.height_margin = s.number("height_margin", p.height_margin, Dim::kLength, Range::any(),
                             "added to every hit height");
  p.ground_height = s.number("ground_height", p.ground_height, Dim::kLength, Range::any(),
                             "height of an empty cell (world z)");
  const std::string f = s.choice("filter", "average", {"none", "average", "first_order"},
                                 "smoothing: Eq. 88 averaging window or Eq. 89 spatial filter");
  p.filter = f == "none"          ? GridFilter::kNone
             : f == "first_order" ? GridFilter::kFirstOrder
                                  : GridFilter::kAverage;
  p.average_half_x = static_cast<int>(s.integer("average_half_x", p.average_half_x, 0, 500,
                                                "Eq. 88 a: half window along x [cells]"));
  p.average_half_y = static_cast<int>(s.integer("average_half_y", p.average_half_y, 0, 500,
                                                "Eq. 88 b: half window along y [cells]"));
  p.first_order_tau = s.number("first_order_tau", p.first_order_tau, Dim::kLength,
                               Range::positive(), "Eq. 89 tau_r (alpha = d / (d + tau_r))");
  p.first_order_bidirectional = s.boolean("first_order_bidirectional", p.first_order_bidirectional,
                                          "also run Eq. 89 backwards (no spatial lag)");
  p.unseen_top_extra = s.number("unseen_top_extra", p.unseen_top_extra, Dim::kLength,
                                Range::non_negative(), "height added where the top is not seen");
  p.unseen_lateral_extent = s.number(
      "unseen_lateral_extent", p.unseen_lateral_extent, Dim::kLength, Range::non_negative(),
      "an obstacle continues this far along y into cells no beam has looked at (0: off)");
  p.update_period = s.number("update_period", p.update_period, Dim::kTime, Range::positive(),
                             "grid update period");
  p.snapshot_period = s.number("snapshot_period", p.snapshot_period, Dim::kTime,
                               Range::non_negative(), "grid snapshot logging period (0: never)");
  p.snapshot_binary = s.boolean("snapshot_binary", p.snapshot_binary,
                                "also log every cell of each snapshot in grid_snapshots.bin");
  p.snapshot_min_height =
      s.number("snapshot_min_height", p.snapshot_min_height, Dim::kLength, Range::non_negative(),
               "grid.csv logs the cells whose raw or filtered height is above ground + this");
  if (p.unseen_lateral_extent > p.cells * p.cell_size) {
    s.fail("unseen_lateral_extent", "a distance of at most the grid width");
  }
  if (p.safety_margin > 0.25 * p.cells * p.cell_size) {
    s.fail("safety_margin", "a margin of at most a quarter of the grid width");
  }
  return p;
}

SaturationParams parse_saturation_params(core::Section& s) {
  SaturationParams p;
  p.enabled = s.boolean("enabled", p.enabled, "detect sensor saturation (thesis §6.3)");
  p.window = s.number("window", p.window, Dim::kTime, Range::positive(),
                      "beams older than this are forgotten (one yaw sweep)");
  p.edge_band = s.number("edge_band", p.edge_band, Dim::kAngle, Range::positive(),
                         "width of the top band of the vertical view");
  p.min_edge_hits = static_cast<int>(
      s.integer("min_edge_hits", p.min_edge_hits, 1, 100000, "obstacle hits in the top band"));
  p.lateral_bins = static_cast<int>(
      s.integer("lateral_bins", p.lateral_bins, 1, 1000, "azimuth bins that must all be hit"));
  p.min_lateral_span = s.number("min_lateral_span", p.min_lateral_span, Dim::kAngle,
                                Range::non_negative(), "swept azimuth needed for a verdict");
  p.min_obstacle_height = s.number("min_obstacle_height", p.min_obstacle_height, Dim::kLength,
                                   Range::non_negative(), "hits above ground + this are obstacles");
  p.max_beams = static_cast<int>(
      s.integer("max_beams", p.max_beams, 1, 10000000, "capacity of the beam window"));
  return p;
}

CuboidParams parse_cuboid_params(core::Section& s) {
  CuboidParams p;
  p.blob_threshold = s.number("blob_threshold", p.blob_threshold, Dim::kLength,
                              Range::non_negative(), "obstacle if filtered height > ground + this");
  p.min_blob_cells = static_cast<int>(
      s.integer("min_blob_cells", p.min_blob_cells, 1, 1000000, "smaller blobs are dropped"));
  p.eight_connected = s.boolean("eight_connected", p.eight_connected, "8-connected blobs");
  p.merge_overlap_ratio = s.number("merge_overlap_ratio", p.merge_overlap_ratio, Dim::kFraction,
                                   Range::unit(), "merge if overlap / smaller area > this");
  p.update_period = s.number("update_period", p.update_period, Dim::kTime, Range::positive(),
                             "database update period");
  return p;
}

GlobalPathParams parse_global_path_params(core::Section& s) {
  GlobalPathParams p;
  p.clearance_horizontal = s.number("clearance_horizontal", p.clearance_horizontal, Dim::kLength,
                                    Range::non_negative(), "node distance from cuboid sides");
  p.clearance_vertical = s.number("clearance_vertical", p.clearance_vertical, Dim::kLength,
                                  Range::non_negative(), "node height over cuboid tops");
  p.check_fraction =
      s.number("check_fraction", p.check_fraction, Dim::kFraction, Range{0.0, 1.0, true, false},
               "segments keep this fraction of the clearances");
  p.merge_distance = s.number("merge_distance", p.merge_distance, Dim::kLength,
                              Range::non_negative(), "nodes closer than this are merged");
  p.speed = s.number("speed", p.speed, Dim::kSpeed, Range::positive(), "V of Eq. 93 and time");
  p.climb_rate_max = s.number("climb_rate_max", p.climb_rate_max, Dim::kSpeed, Range::positive(),
                              "vertical speed for time costs");
  p.accel_max = s.number("accel_max", p.accel_max, Dim::kAccel, Range::positive(),
                         "acceleration limit of the Eq. 93 check");
  p.accel_margin = s.number("accel_margin", p.accel_margin, Dim::kNone, Range::positive(),
                            "factor on accel_max for the Eq. 93 check");
  p.check_vertical_accel =
      s.boolean("check_vertical_accel", p.check_vertical_accel, "Eq. 93 also on z");
  p.accel_fallback = s.boolean("accel_fallback", p.accel_fallback,
                               "if nothing passes Eq. 93, take the least-violating path");
  p.accel_penalty = s.number("accel_penalty", p.accel_penalty, Dim::kNone, Range::positive(),
                             "cost added per Eq. 93 violation in the fallback search [m or s]");
  const std::string o =
      s.choice("objective", "shortest", {"shortest", "fastest"}, "DP edge cost: length or time");
  p.objective = o == "fastest" ? PathObjective::kFastest : PathObjective::kShortest;
  p.lateral_extension = s.number("lateral_extension", p.lateral_extension, Dim::kLength,
                                 Range::non_negative(), "widening of laterally saturated cuboids");
  p.min_node_height = s.number("min_node_height", p.min_node_height, Dim::kLength,
                               Range::non_negative(), "lowest node height above ground");
  p.output_spacing = s.number("output_spacing", p.output_spacing, Dim::kLength, Range::positive(),
                              "spacing of the interpolated path");
  p.update_period = s.number("update_period", p.update_period, Dim::kTime, Range::positive(),
                             "global path search period");
  return p;
}

PerceptionParams parse_perception_params(core::Section& s) {
  PerceptionParams p;
  {
    core::Section g = s.section("grid", "obstacle grid (thesis §5.4.1)");
    p.grid = parse_grid_params(g);
    g.finish();
  }
  {
    core::Section g = s.section("saturation", "sensor saturation detection (thesis §6.3)");
    p.saturation = parse_saturation_params(g);
    g.finish();
  }
  {
    core::Section g = s.section("cuboids", "cuboid database (thesis §5.4.2)");
    p.cuboids = parse_cuboid_params(g);
    g.finish();
  }
  {
    core::Section g = s.section("global_path", "global path search (thesis §5.5)");
    p.global_path = parse_global_path_params(g);
    g.finish();
  }
  {
    core::Section g = s.section("returns", "false-return rejection before the grid (issue 19)");
    p.returns = parse_return_filter_params(g);
    g.finish();
  }
  p.saturation.ground_height = p.grid.ground_height;
  p.global_path.ground_height = p.grid.ground_height;
  // What counts as an obstacle is the saturation detector's threshold, for the continuation too.
  p.grid.unseen_obstacle_height = p.saturation.min_obstacle_height;
  p.cuboid_file = s.file_path("cuboid_file", false, "cuboid database JSON loaded before flight");
  return p;
}

}  // namespace ofn::perception
