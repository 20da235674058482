/** @brief Odometry drift over path lengths: the KITTI odometry metric, with height drift apart. */
#pragma once

#include <Eigen/Geometry>

#include <cstddef>
#include <vector>

namespace ins_ndt_fdie {

struct OdometryDriftOptions {
  std::vector<double> lengths_m = {100, 200, 300, 400, 500, 600, 700, 800};  ///< [m]
  int step_frames = 10;  ///< a segment starts at every step_frames-th frame (KITTI devkit: 10)
};

/** The drift of the segments of one length (or of all of them: length_m = 0). */
struct DriftStatistics {
  double length_m = 0.0;
  size_t segments = 0;
  double translation_percent = 0.0;    ///< mean of |t_err| / length * 100
  double rotation_deg_per_100m = 0.0;  ///< mean of angle(R_err) / length, in deg per 100 m
  double height_percent = 0.0;         ///< mean of |e_up| / length * 100
};

struct OdometryDrift {
  DriftStatistics overall;  ///< over every segment of every length (the KITTI number)
  std::vector<DriftStatistics> by_length;  ///< lengths with at least one segment
};

/**
 * KITTI odometry drift (Geiger et al. 2012, devkit evaluate_odometry): for every start frame
 * f (every step_frames-th) and length L, the end frame l is the first whose reference path
 * length from f is >= L; the relative pose error is E = (Tr_f^-1 Tr_l)^-1 (Te_f^-1 Te_l), and
 * the segment contributes |t(E)| / L and angle(R(E)) / L. Segments that would end after the
 * last frame are not counted. `reference` and `estimate` are paired poses (body -> world) of
 * the same frames; the estimate's world frame is arbitrary (odometry starts anywhere).
 * Height drift: e_up = [Rr_f Re_f^T (pe_l - pe_f) - (pr_l - pr_f)]_z, the vertical error in the
 * reference world frame (z up) of the segment's end after aligning its start poses.
 * Sizes must match (std::invalid_argument otherwise); an empty result if no segment fits.
 */
OdometryDrift kittiOdometryDrift(const std::vector<Eigen::Isometry3d>& reference,
                                 const std::vector<Eigen::Isometry3d>& estimate,
                                 const OdometryDriftOptions& options = {});

}  // namespace ins_ndt_fdie
