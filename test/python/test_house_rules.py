"""House rules of DESIGN.md section 2 that a reader relies on."""
import re
import subprocess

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


CXX_SUFFIXES = (".h", ".hpp", ".cpp")
RELATIVE_INCLUDE = re.compile(r'#include\s*"\.\./')


def cxx_files(*dirs):
    for d in dirs:
        for path in sorted((SOURCE_DIR / d).rglob("*")):
            if path.suffix in CXX_SUFFIXES:
                yield path


def test_includes_go_through_the_include_path():
    """Headers of other folders are found through the targets' include directories, never by
    a relative path (which ties a file to where it sits and hides the dependency in CMake)."""
    offenders = [str(p.relative_to(SOURCE_DIR)) for p in
                 cxx_files("src", "plugins", "include", "bench", "test", "fuzz")
                 if RELATIVE_INCLUDE.search(p.read_text())]
    assert not offenders, f"relative includes: {offenders}"


def plugin_header_includes(*dirs):
    """`file: include` of the files under dirs that include a plugin's header: a name of a
    header under plugins/ that is neither next to the including file nor under include/."""
    plugin_headers = {p.name for p in (SOURCE_DIR / "plugins").rglob("*.h")}
    include = re.compile(r'#include\s*[<"]([^>"]+)[>"]')
    found = []
    for path in cxx_files(*dirs):
        for name in include.findall(path.read_text()):
            local = (path.parent / name).exists() or (SOURCE_DIR / "include" / name).exists()
            if name.startswith(("plugins/", "../")) or \
                    (name.split("/")[-1] in plugin_headers and not local):
                found.append(f"{path.relative_to(SOURCE_DIR)}: {name}")
    return found


def test_src_and_include_include_no_plugin_header():
    """The core, the data sources, the simulator, the programs and the ROS layer sit below or
    beside the plugins and see them through include/ins_ndt_fdie only: the models they share
    with a plugin (Earth model, IMU grades) live there, and a host reads a plugin's outputs as
    events (e.g. a DynamicMap's maps: map_events.h), never through the plugin's classes."""
    offenders = plugin_header_includes("src", "include")
    assert not offenders, f"plugin headers outside the plugins: {offenders}"


def test_io_library_links_no_roscpp():
    cmake = (SOURCE_DIR / "CMakeLists.txt").read_text()
    io = re.search(r"target_link_libraries\(ins_ndt_fdie_io(.*?)\)", cmake, re.S).group(1)
    assert "catkin_LIBRARIES" not in io and not re.search(r"\broscpp\b", io), io


def test_cxx_files_are_clang_formatted():
    """Every tracked C++ file is as clang-format leaves it with the committed .clang-format
    (scripts/format applies it; includes are not re-sorted, their order can matter)."""
    result = subprocess.run([str(SOURCE_DIR / "scripts" / "format"), "--check"],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
