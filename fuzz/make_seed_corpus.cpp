/**
 * @brief Writes the fuzz seed corpus (small files): serialized clouds and fixes, Velodyne
 * packets and a short rawlog cut from Debian's MRPT datasets, small bags (plain, lz4, bz2)
 * and the shipped YAML files.
 * Usage: ins_ndt_fdie_fuzz_seeds SOURCE_DIR OUT_DIR   (then commit OUT_DIR = fuzz/corpus)
 */
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/obs/CObservationVelodyneScan.h>
#include <mrpt/obs/CRawlog.h>
#include <mrpt/serialization/CArchive.h>
#include <tf2_msgs/TFMessage.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "bag_fixtures.h"

namespace fs = std::filesystem;
using namespace ins_ndt_fdie;

namespace {

void writeBytes(const fs::path& path, const std::vector<uint8_t>& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

template <class Message>
std::vector<uint8_t> serialized(const Message& m) {
  std::vector<uint8_t> bytes(ros::serialization::serializationLength(m));
  ros::serialization::OStream stream(bytes.data(), static_cast<uint32_t>(bytes.size()));
  ros::serialization::serialize(stream, m);
  return bytes;
}

void writeMessageSeeds(const fs::path& out) {
  writeBytes(out / "pointcloud2/velodyne_8_points", serialized(test::makeCloud(10.0, 8)));
  writeBytes(out / "pointcloud2/no_time_field", serialized(test::makeCloud(10.0, 4, false)));
  writeBytes(out / "pointcloud2/nan_point", serialized(test::makeCloud(10.0, 4, true, true)));
  writeBytes(out / "navsatfix/single", serialized(test::makeFix(10.0, 22.3, 114.1, 5.0)));
  auto unknown =
      test::makeFix(11.0, -33.9, 151.2, 40.0, sensor_msgs::NavSatStatus::STATUS_GBAS_FIX);
  unknown.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
  writeBytes(out / "navsatfix/dgnss_unknown_covariance", serialized(unknown));
  writeBytes(out / "navsatfix/no_fix", serialized(test::makeFix(12.0, 0, 0, 0, -1)));
}

/** The first observations of a Debian MRPT dataset rawlog. */
std::vector<mrpt::obs::CObservation::Ptr> firstObservations(const std::string& path, size_t n) {
  std::vector<mrpt::obs::CObservation::Ptr> out;
  mrpt::io::CFileGZInputStream file(path);
  auto archive = mrpt::serialization::archiveFrom(file);
  mrpt::obs::CActionCollection::Ptr actions;
  mrpt::obs::CSensoryFrame::Ptr frame;
  mrpt::obs::CObservation::Ptr observation;
  size_t entry = 0;
  while (out.size() < n && mrpt::obs::CRawlog::getActionObservationPairOrObservation(
                               archive, actions, frame, observation, entry)) {
    if (observation) out.push_back(observation);
  }
  return out;
}

void writeMrptSeeds(const fs::path& out) {
  const std::string datasets = "/usr/share/mrpt/datasets/";
  auto velodyne = firstObservations(datasets + "test_velodyne_VLP16.rawlog", 1);
  using mrpt::obs::CObservationVelodyneScan;
  auto scan =
      velodyne.empty() ? nullptr : std::dynamic_pointer_cast<CObservationVelodyneScan>(velodyne[0]);
  if (!scan) {
    std::cerr << "no Velodyne scan in " << datasets << " (package mrpt-common): skipped\n";
    return;
  }
  using Packet = mrpt::obs::CObservationVelodyneScan::TVelodyneRawPacket;
  for (size_t packets : {1, 3}) {
    std::vector<uint8_t> bytes = {10, 65};  // min range 1 m, max range 130 m
    const auto* first = reinterpret_cast<const uint8_t*>(scan->scan_packets.data());
    bytes.insert(bytes.end(), first, first + packets * sizeof(Packet));
    writeBytes(out / ("velodyne/vlp16_" + std::to_string(packets) + "_packets"), bytes);
  }
  // A short plain rawlog: GNSS observations and one Velodyne sweep cut to 2 packets.
  scan->scan_packets.resize(2);
  fs::create_directories(out / "rawlog");
  mrpt::io::CFileOutputStream file((out / "rawlog/rtk_and_velodyne.rawlog").string());
  auto archive = mrpt::serialization::archiveFrom(file);
  for (const auto& o : firstObservations(datasets + "test_rtk_path.rawlog", 6)) archive << *o;
  archive << *scan;
}

void writeBag(const fs::path& path, rosbag::compression::CompressionType compression) {
  fs::create_directories(path.parent_path());
  rosbag::Bag bag(path.string(), rosbag::bagmode::Write);
  bag.setCompression(compression);
  tf2_msgs::TFMessage tf;
  tf.transforms.resize(1);
  tf.transforms[0].header.frame_id = "base_link";
  tf.transforms[0].child_frame_id = "velodyne";
  tf.transforms[0].transform.rotation.w = 1.0;
  bag.write("/tf_static", ros::Time(100.0), tf);
  for (int i = 0; i < 6; ++i) {
    const double t = 100.0 + 0.1 * i;
    bag.write("/imu/data", ros::Time(t), test::makeImu(t));
    if (i % 3 == 0) {
      bag.write("/gnss/fix", ros::Time(t), test::makeFix(t, 22.3, 114.1, 5.0));
      geometry_msgs::TwistWithCovarianceStamped v;
      v.header.stamp.fromSec(t);
      v.twist.twist.linear.x = 5.0;
      v.twist.covariance[0] = v.twist.covariance[7] = v.twist.covariance[14] = 0.01;
      bag.write("/gnss/vel", ros::Time(t), v);
      bag.write("/velodyne_points", ros::Time(t), test::makeCloud(t, 6));
    }
  }
}

void writeYamlSeeds(const fs::path& source, const fs::path& out) {
  const fs::path cfg = source / "launch_cfg";
  for (const auto& [folder, harness] :
       {std::pair{"pipelines", "pipeline_yaml"}, std::pair{"scenarios", "scenario_yaml"}}) {
    fs::create_directories(out / harness);
    for (const auto& f : fs::directory_iterator(cfg / folder))
      if (f.is_regular_file() && f.path().extension() == ".yaml")
        fs::copy_file(f.path(), out / harness / f.path().filename(),
                      fs::copy_options::overwrite_existing);
  }
  // params_yaml: one selector byte (the plugin, see fuzz_params_yaml.cpp), then the file.
  const std::pair<char, const char*> params[] = {{0, "gnss_only.yaml"},
                                                 {1, "ins_gnss_filter.yaml"},
                                                 {2, "ndt_matcher.yaml"},
                                                 {3, "fdie_arbitrator.yaml"}};
  fs::create_directories(out / "params_yaml");
  for (const auto& [selector, file] : params) {
    std::ifstream in(cfg / "params" / file, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<uint8_t> bytes = {static_cast<uint8_t>(selector)};
    bytes.insert(bytes.end(), text.begin(), text.end());
    writeBytes(out / "params_yaml" / file, bytes);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: ins_ndt_fdie_fuzz_seeds SOURCE_DIR OUT_DIR\n";
    return 2;
  }
  const fs::path source = argv[1], out = argv[2];
  writeMessageSeeds(out);
  writeMrptSeeds(out);
  writeBag(out / "bag/small_plain.bag", rosbag::compression::Uncompressed);
  writeBag(out / "bag/small_lz4.bag", rosbag::compression::LZ4);
  writeBag(out / "bag/small_bz2.bag", rosbag::compression::BZ2);
  writeYamlSeeds(source, out);
  std::cout << "seed corpus written to " << out << "\n";
  return 0;
}
