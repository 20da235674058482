"""House rules of DESIGN.md section 2 that a reader relies on."""
import re

from conftest import SOURCE_DIR

ROS_INCLUDE = re.compile(r'#include\s*[<"](ros/|nodelet/|pluginlib/|tf2_ros/)')
ROS_FREE_DIRS = ["src/core", "src/io", "src/sim", "plugins", "include"]


def test_ros_free_code_includes_no_ros_headers():
    offenders = []
    for d in ROS_FREE_DIRS:
        for path in (SOURCE_DIR / d).rglob("*"):
            if path.suffix in (".h", ".hpp", ".cpp", ".cc") and ROS_INCLUDE.search(path.read_text()):
                offenders.append(str(path.relative_to(SOURCE_DIR)))
    assert not offenders, f"ROS headers in ROS-free code: {offenders}"


def test_core_library_does_not_link_roscpp():
    cmake = (SOURCE_DIR / "CMakeLists.txt").read_text()
    core = re.search(r"target_link_libraries\(ins_ndt_fdie_core(.*?)\)", cmake, re.S).group(1)
    assert "catkin_LIBRARIES" not in core and "roscpp" not in core


def test_generated_messages_are_included_only_through_messages_h():
    """src/ros/messages.h renames the generated messages' namespace (see there): a direct
    include elsewhere would give a second, clashing type."""
    generated = re.compile(
        r'#include\s*[<"]ins_ndt_fdie/(NavState|ScanMatch|FdieDecision|IntegrityStatus|Octomap|SaveMap)\.h')
    offenders = []
    for d in ["src", "test", "plugins", "include", "bench"]:
        for path in (SOURCE_DIR / d).rglob("*"):
            if path.suffix in (".h", ".hpp", ".cpp") and path.name != "messages.h" \
                    and generated.search(path.read_text()):
                offenders.append(str(path.relative_to(SOURCE_DIR)))
    assert not offenders, f"generated message headers included directly: {offenders}"
