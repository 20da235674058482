/** @brief Checks the length fields of the next serialized MRPT object of a rawlog. */
#pragma once

#include "rawlog_lookahead_stream.h"

#include <string>

namespace ins_ndt_fdie {

struct RawlogObjectCheck {
  enum class Status {
    kVerified,       ///< every length field of the object fits in the file
    kNotModelled,    ///< fits up to a class, version or field the check does not model
    kCorruptLength,  ///< a length field asks for more bytes than the file holds
  };
  Status status = Status::kVerified;
  uint64_t bytes = 0;  ///< kVerified: the serialized object's length, header and end flag included
  std::string detail;  ///< kCorruptLength: which field of which class, and its value
};

/**
 * Walks the next MRPT-serialized object at the stream's read position, without reading it, with
 * the layouts of MRPT 2.5's deserializers: CObservationGPS (every version and GNSS message),
 * CObservationIMU, CObservationVelodyneScan, CObservationComment, CSensoryFrame, CPose3D and
 * the matrices inside them. MRPT sizes a std::string or std::vector from the length it reads
 * before it reads the elements, so a corrupt length in one entry costs gigabytes and minutes;
 * this check finds such a length first (bounded by the bytes the file holds, not by the
 * length). Classes and versions outside the list are kNotModelled: MRPT reads them unchecked.
 */
RawlogObjectCheck checkNextRawlogObject(RawlogLookaheadStream& stream);

}  // namespace ins_ndt_fdie
