/**
 * @brief `ins_ndt_fdie bench map`, part 1 (the truth poses) and what both parts share: the
 * options, the DynamicMap params of the bench and the drive-map quality row against the world.
 */
#pragma once

#include "map_bench.h"

#include <sim_source.h>

#include "dynamic_map.h"

#include <ins_ndt_fdie/pipeline.h>

#include <octomap/OcTree.h>

#include <memory>
#include <string>
#include <vector>

namespace ins_ndt_fdie::map_bench {

struct Options {
  std::string scenario = "launch_cfg/scenarios/urban_loop.yaml";
  std::string pipeline = "launch_cfg/pipelines/ins_gnss_lidar.yaml";
  std::string solutions = "ins_gnss_fi,ndt,ndt_fde,ins_gnss_lidar,rts";
  double duration_s = -1.0, resolution_m = 0.2, range_m = 40.0;
  int baseline_every = 10;
  std::string json_path, md_path;
  std::string extra_params;  ///< DynamicMap params (YAML) over the bench's, for experiments
  std::vector<double> truth_offsets_m;  ///< horizontal pose offsets of more truth-pose maps
};

/** [m] A truth point this close to a cell face lies on it (the world's surfaces at whole
 *  metres and z = 0 are within float rounding of the faces of 0.2 m cells). */
constexpr double kFaceToleranceM = 1e-4;

/** The static world's cells: each surface point in its floor() cell, and with the points on
 *  a cell face in both cells (CellSet). */
struct TruthCells {
  CellSet cells, on_faces;
};

/** The DynamicMap params of the benchmark: resolution and range of the options. */
mrpt::containers::yaml mapParams(const Options& o, const std::string& solution,
                                 const std::string& drive_solution);

/** The DynamicMap's drive-map row of the quality table.
 *  @param stamp_offset_s the scenario time of stamp t is t - stamp_offset_s (the pipeline's
 *  stamps are UTC, the truth run's scenario time). */
QualityRow qualityRow(const std::string& name, DynamicMap& map, const TruthCells& truth,
                      const std::vector<uint64_t>& dynamic_cells, const sim::Simulation& sim,
                      double stamp_offset_s);

/** Feeds events to the maps of the truth run. */
class Feeder : public mrpt::system::CObservable {
 public:
  void send(const mrpt::system::mrptEvent& e) const { publishEvent(e); }
};

/** Part 1: the truth poses, scan by scan; the baseline (OcTree::insertPointCloud) gets the
 *  same points every baseline_every-th scan. */
class TruthRun {
 public:
  TruthRun(const sim::Simulation& simulation, const Options& o, const TruthCells& truth);
  void scan(size_t k);
  void finish(MapBenchReport& report);
  const std::vector<uint64_t>& dynamicCells() const { return dynamic_cells_; }

 private:
  /** The truth-deskewed returns in range, in the map: the baseline's input; the moving
   *  objects' cells go to the ghost tracker. */
  void trackMovingObjects(const sim::SimulatedSweep& sweep, const Eigen::Isometry3d& sensor,
                          double t0, octomap::Pointcloud* cloud);

  const sim::Simulation& simulation_;
  const Options& o_;
  const TruthCells& truth_;
  /** A truth-pose map whose poses are shifted by a constant horizontal offset. */
  struct OffsetMap {
    double offset_m;
    std::shared_ptr<DynamicMap> map;
    std::unique_ptr<Feeder> feeder;
  };

  std::shared_ptr<DynamicMap> map_;
  Feeder feeder_;
  std::vector<OffsetMap> offset_maps_;
  octomap::OcTree baseline_;
  GhostTracker ghosts_{2.0};
  std::vector<uint64_t> dynamic_cells_;
  double next_epoch_t_ = 0.0;
  std::vector<double> local_ms_, local_on_baseline_, baseline_ms_, prepare_, forget_, points_,
      updates_, local_wall_ms_, local_wall_on_baseline_, baseline_wall_ms_;
};

}  // namespace ins_ndt_fdie::map_bench
