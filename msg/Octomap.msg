# A 3D map in binary format, as an octree: exactly octomap_msgs/Octomap's fields, so that the
# md5sum (9a45536b45c5e409cd49f04bb2d9999f) and the wire format are the same and octomap_msgs
# subscribers and rviz plugins read it.
Header header

# Flag to denote a binary (only free/occupied) or full occupancy octree (.bt/.ot file)
bool binary

# Class id of the contained octree
string id

# Resolution (in m) of the smallest octree nodes
float64 resolution

# binary serialization of octree, use conversions.h to read and write octrees
int8[] data
