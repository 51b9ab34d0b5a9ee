// Readers of recorded scans (3DTK, PCD, PLY) on the real data in ../shared/data, with PCL's own
// readers as the oracle, and their errors on bad files.
#include <gtest/gtest.h>

#include <limits>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <sys/stat.h>

#include <fstream>

#include "nbv/drivers/io/recorded_scans.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "test_worlds.hpp"

namespace nbv::drivers {
namespace {

void write_text(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

// The message of the FileError `read` throws ("" when it does not throw).
template <typename Read>
std::string error_of(Read&& read) {
    try {
        read();
    } catch (const FileError& e) {
        return e.what();
    }
    return "";
}

TEST(RecordedScans, ThreeDtkPointsAndPosesAreConvertedToOurFrame) {
    // A 3DTK point 1 m forward, 2 m right, 0.5 m up is (1, -2, 0.5) in ours.
    EXPECT_TRUE(point_from_3dtk({200, 50, 100}).isApprox(Eigen::Vector3f(1, -2, 0.5)));
    // A 3DTK rotation about its y (up) axis by +90 deg turns forward (z) into x (right):
    // ours turns +x (forward) into -y (right), a rotation about +z by -90 deg.
    const Eigen::Isometry3d T = pose_from_3dtk({100, 0, 0}, {0, 90, 0});
    EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitY(), 1e-12));
    EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(0, -1, 0)));
    EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
    // Consistency: transforming a converted point by the converted pose is converting the point
    // transformed in 3DTK's frame.
    const Eigen::Vector3d t(12, -30, 150), euler(1.4, -0.9, 20);
    const Eigen::Vector3d p(30, 40, 500);
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(euler.x() * M_PI / 180, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(euler.y() * M_PI / 180, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(euler.z() * M_PI / 180, Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
    const Eigen::Vector3f expected = point_from_3dtk(R * p + t);
    const Eigen::Vector3f got = (pose_from_3dtk(t, euler) * point_from_3dtk(p).cast<double>()).cast<float>();
    EXPECT_TRUE(got.isApprox(expected, 1e-5f));
}

TEST(RecordedScans, ThreeDtkCorridorReadsWithItsPoseAndDropsInvalidRanges) {
    const auto dir = testing::shared_data_dir() / "3dtk_corridor";
    const RecordedScan scan = read_recorded_scan(dir / "scan001.3d", RecordedFormat::ThreeDtk);
    EXPECT_EQ(scan.name, "scan001");
    EXPECT_EQ(scan.points.size() + scan.dropped, 81360u);
    EXPECT_GT(scan.dropped, 2000u);  // ~10 cm no-returns and the 32.76 m clip values
    for (const auto& p : scan.points) {
        ASSERT_GE(p.norm(), 0.2f);
        ASSERT_LE(p.norm(), 30.0f);
    }
    ASSERT_TRUE(scan.T_map_scan.has_value());
    // About 1.57 m down the corridor (its x in ours), a little below a degree or so turned.
    EXPECT_NEAR(scan.T_map_scan->translation().x(), 1.569, 1e-3);
    EXPECT_NEAR(scan.T_map_scan->translation().y(), 0.031, 1e-3);
    EXPECT_NEAR(scan.T_map_scan->translation().z(), -0.075, 1e-3);
    const auto files = list_recorded_scans(dir, RecordedFormat::ThreeDtk);
    ASSERT_EQ(files.size(), 3u);
    EXPECT_EQ(files[2].filename(), "scan002.3d");
}

TEST(RecordedScans, PcdAsciiAndCompressedMatchPcl) {
    const auto data = testing::shared_data_dir();
    for (const auto& path : {data / "pcl_bunny" / "bun0.pcd", data / "pcl_room" / "room_scan1.pcd"}) {
        SCOPED_TRACE(path.string());
        const RecordedScan ours = read_pcd(path);
        pcl::PointCloud<pcl::PointXYZ> theirs;
        ASSERT_EQ(pcl::io::loadPCDFile(path.string(), theirs), 0);
        ASSERT_EQ(ours.points.size(), theirs.size());
        for (std::size_t i = 0; i < theirs.size(); i += 97) {
            ASSERT_EQ(ours.points[i].x(), theirs[i].x);
            ASSERT_EQ(ours.points[i].y(), theirs[i].y);
            ASSERT_EQ(ours.points[i].z(), theirs[i].z);
        }
    }
    EXPECT_EQ(read_pcd(data / "pcl_bunny" / "bun0.pcd").normals.size(), 397u);
    EXPECT_TRUE(read_pcd(data / "pcl_bunny" / "bun4.pcd").normals.empty());
}

TEST(RecordedScans, OurPlyAndPcdReadBackWithRemissionAndColor) {
    ScanMesh m;
    m.vertices = {{1, 2, 3}, {4, 5, 6}};
    m.normals = {{0, 0, 1}, {1, 0, 0}};
    m.remission = {0.25f, 0.75f};
    m.colors = {{255, 0, 10}, {1, 2, 3}};
    const auto dir = testing::temp_dir("recorded_roundtrip");
    for (const char* name : {"a.ply", "a.pcd"}) {
        SCOPED_TRACE(name);
        write_scan(dir / name, m, Eigen::Isometry3d::Identity());
        const RecordedScan s = std::string(name) == "a.ply" ? read_ply(dir / name) : read_pcd(dir / name);
        ASSERT_EQ(s.points.size(), 2u);
        EXPECT_TRUE(s.points[1].isApprox(Eigen::Vector3f(4, 5, 6)));
        ASSERT_EQ(s.normals.size(), 2u);
        EXPECT_TRUE(s.normals[1].isApprox(Eigen::Vector3f(1, 0, 0)));
        ASSERT_EQ(s.remission.size(), 2u);
        EXPECT_FLOAT_EQ(s.remission[0], 0.25f);
        ASSERT_EQ(s.colors.size(), 2u);
        EXPECT_EQ(s.colors[0], (Rgb8{255, 0, 10}));
    }
    write_text(dir / "ascii.ply",
               "ply\nformat ascii 1.0\ncomment two points\nelement vertex 2\nproperty float x\n"
               "property float y\nproperty float z\nproperty uchar intensity\nend_header\n"
               "1 2 3 255\n4 5 6 51\n");
    const RecordedScan a = read_ply(dir / "ascii.ply");
    ASSERT_EQ(a.points.size(), 2u);
    EXPECT_FLOAT_EQ(a.remission[1], 0.2f);  // scaled by the largest value
    EXPECT_TRUE(a.triangles.empty());
}

TEST(RecordedScans, PlyFacesReadBackAsTriangles) {
    ScanMesh m;
    m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    m.normals.assign(4, Eigen::Vector3f(0, 0, 1));
    m.remission.assign(4, 0.5f);
    m.colors.assign(4, Rgb8{1, 2, 3});
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    const auto dir = testing::temp_dir("recorded_faces");
    write_scan(dir / "mesh.ply", m, Eigen::Isometry3d::Identity());
    const RecordedScan binary = read_ply(dir / "mesh.ply");
    ASSERT_EQ(binary.triangles.size(), 2u);
    EXPECT_EQ(binary.triangles[1], Eigen::Vector3i(0, 2, 3));
    // ASCII, with a quad (two triangles of a fan) after a triangle.
    const std::string header =
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
        "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
    write_text(dir / "quad.ply", header + "3 0 1 2\n4 0 1 2 3\n");
    const RecordedScan ascii = read_ply(dir / "quad.ply");
    ASSERT_EQ(ascii.triangles.size(), 3u);
    EXPECT_EQ(ascii.triangles[2], Eigen::Vector3i(0, 2, 3));
    // Indices past the vertices and truncated faces name the file and line.
    write_text(dir / "bad_index.ply", header + "3 0 1 7\n3 0 1 2\n");
    EXPECT_NE(error_of([&] { read_ply(dir / "bad_index.ply"); }).find("bad_index.ply:14: face 0 names vertex 7 of 4"),
              std::string::npos) << error_of([&] { read_ply(dir / "bad_index.ply"); });
    write_text(dir / "few_faces.ply", header + "3 0 1 2\n");
    EXPECT_NE(error_of([&] { read_ply(dir / "few_faces.ply"); }).find("truncated: 1 of 2 faces"), std::string::npos);
    std::string cut = testing::read_file(dir / "mesh.ply");
    cut.resize(cut.size() - 6);
    write_text(dir / "cut.ply", cut);
    EXPECT_NE(error_of([&] { read_ply(dir / "cut.ply"); }).find("face 1"), std::string::npos)
        << error_of([&] { read_ply(dir / "cut.ply"); });
}

TEST(RecordedScans, BadFilesNameTheFileAndLine) {
    const auto dir = testing::temp_dir("recorded_bad");
    const std::string pcd_header =
        "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\n"
        "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n";
    struct Case {
        const char* file;
        std::string content;
        const char* expected;  // a part of the message
    };
    const std::vector<Case> cases = {
        {"empty.pcd", "", "empty.pcd: the file is empty"},
        {"truncated.pcd", pcd_header + "1 2 3\n4 5 6\n", "truncated.pcd:13: truncated: 2 of 3 points"},
        {"nan.pcd", pcd_header + "1 2 3\nnan 5 6\n7 8 9\n", "nan.pcd:13: point 1 has a NaN"},
        {"word.pcd", pcd_header + "1 2 3\n4 x 6\n7 8 9\n", "word.pcd:13: not a number: 'x'"},
        {"columns.pcd", pcd_header + "1 2 3\n4 5\n7 8 9\n", "columns.pcd:13: expected 3 values, found 2"},
        {"header.pcd", "hello\n", "header.pcd:1: not a PCD file"},
        {"nodata.pcd", "VERSION 0.7\nFIELDS x y z\n", "nodata.pcd:2: truncated header: no DATA line"},
        {"short.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 5\nPOINTS 5\nDATA binary\nabc",
         "short.pcd:7: truncated binary data"},
        {"noxyz.pcd", "VERSION 0.7\nFIELDS a\nSIZE 4\nTYPE F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1\n",
         "noxyz.pcd:7: no x y z fields"},
        {"ply.ply", "PLY\n", "ply.ply:1: not a PLY file"},
        {"big.ply", "ply\nformat binary_big_endian 1.0\nend_header\n", "big.ply:2: unsupported PLY format"},
        {"short.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                      "property float z\nend_header\n1 2 3\n",
         "short.ply:8: truncated: 1 of 2 vertices"},
        {"nan.3d", "100 0 0\n0 nan 50\n", "nan.3d:2: NaN or infinite coordinate"},
        {"word.3d", "100 0 0\n1 2 three\n", "word.3d:2: expected 3 numbers"},
        {"empty.3d", "\n\n", "empty.3d:2: no valid points"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.file);
        write_text(dir / c.file, c.content);
        const std::filesystem::path path = dir / c.file;
        const std::string ext = path.extension().string();
        const RecordedFormat format = ext == ".3d"   ? RecordedFormat::ThreeDtk
                                      : ext == ".pcd" ? RecordedFormat::Pcd
                                                      : RecordedFormat::Ply;
        const std::string message = error_of([&] { read_recorded_scan(path, format); });
        EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    }
    // A pose file with one line only.
    write_text(dir / "scan000.3d", "100 0 0\n");
    write_text(dir / "scan000.pose", "0 0 0\n");
    EXPECT_NE(error_of([&] { read_3dtk_scan(dir / "scan000.3d"); }).find("scan000.pose:1: truncated"),
              std::string::npos);
    // The extension must match the format.
    EXPECT_NE(error_of([&] { read_recorded_scan(dir / "ply.ply", RecordedFormat::Pcd); })
                  .find("wrong format for the extension"),
              std::string::npos);
    EXPECT_NE(error_of([&] { list_recorded_scans(dir / "nowhere", RecordedFormat::Pcd); }).find("not a directory"),
              std::string::npos);
    EXPECT_THROW(recorded_format_from_name("las"), FileError);
}

TEST(RecordedScans, CorruptCompressedDataIsAnError) {
    const auto room = testing::shared_data_dir() / "pcl_room" / "room_scan2.pcd";
    std::string bytes = testing::read_file(room);
    const std::size_t data = bytes.find("DATA binary_compressed\n") + 23;
    const auto dir = testing::temp_dir("recorded_lzf");
    write_text(dir / "cut.pcd", bytes.substr(0, data + 1000));
    EXPECT_NE(error_of([&] { read_pcd(dir / "cut.pcd"); }).find("cut.pcd:11: truncated compressed data"),
              std::string::npos);
    for (std::size_t i = data + 8; i < data + 4000; i += 7) bytes[i] = static_cast<char>(0xE0);
    write_text(dir / "corrupt.pcd", bytes);
    EXPECT_NE(error_of([&] { read_pcd(dir / "corrupt.pcd"); }).find("corrupt compressed data"),
              std::string::npos);
}

// Headers whose counts the file cannot hold are refused before anything is allocated or read
// for them: 2^60 points of 16 bytes wrap to 0 bytes (read past the mapped file), 2^32 - 1 faces
// (std::bad_alloc). Text grows with the lines read: 10^8 ascii points declared over one line
// zero-filled 3.2 GB before the file was found truncated (14 s); now no more than the line.
TEST(RecordedScans, CountsTheFileCannotHoldAreRefusedFirst) {
    const auto dir = testing::temp_dir("recorded_counts");
    const std::string huge = "1152921504606846976";  // 2^60
    const std::string xyzi = "FIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n";
    const std::string ply_xyz = "property float x\nproperty float y\nproperty float z\n";
    struct Case {
        const char* file;
        std::string content;
        const char* expected;
    };
    const std::vector<Case> cases = {
        {"wrap.pcd", xyzi + "WIDTH " + huge + "\nDATA binary\n",
         "wrap.pcd:5: truncated binary data: 0 bytes, 1152921504606846976 points of 16 bytes expected"},
        {"wrap_lzf.pcd", xyzi + "WIDTH " + huge + "\nDATA binary_compressed\n" + std::string(8, '\0'),
         "wrap_lzf.pcd:5: declares 1152921504606846976 points of 16 bytes: more than compressed data can hold"},
        {"expands.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 100000000\nDATA binary_compressed\n" +
                            std::string("\x10\x00\x00\x00\x00\x8c\x86\x47", 8) + std::string(16, '\0'),
         "expands.pcd:5: corrupt compressed data: 16 bytes cannot hold 1200000000"},
        {"product.pcd", xyzi + "WIDTH 4294967296\nHEIGHT 4294967296\nDATA binary\n",
         "product.pcd:6: WIDTH x HEIGHT overflows"},
        {"ascii.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 100000000\nPOINTS 100000000\nDATA ascii\n1 2 3\n",
         "ascii.pcd:7: truncated: 1 of 100000000 points"},
        {"wrap.ply", "ply\nformat binary_little_endian 1.0\nelement vertex " + huge + "\n" + ply_xyz +
                         "property float intensity\nend_header\n",
         "wrap.ply:3: declares 1152921504606846976 vertices"},
        {"ascii.ply", "ply\nformat ascii 1.0\nelement vertex 1099511627776\n" + ply_xyz + "end_header\n1 2 3\n",
         "ascii.ply:8: truncated: 1 of 1099511627776 vertices"},
        {"faces.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1\n" + ply_xyz +
                          "element face 4294967295\nproperty list uchar int vertex_indices\nend_header\n" +
                          std::string(12, '\0'),
         "faces.ply:7: declares 4294967295 faces"},
        {"skipped.ply", "ply\nformat binary_little_endian 1.0\nelement camera " + huge +
                            "\nproperty float a\nelement vertex 1\n" + ply_xyz + "end_header\n" + std::string(12, '\0'),
         "skipped.ply:3: declares 1152921504606846976 camera records"},
        // Found by the fuzzer (tests/fuzz): a COUNT that sized a 2.4 GB vector before any line
        // was read, and one that the cast to int turned into another count.
        {"count.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 11111111111111111 1 1\nWIDTH 1\nDATA ascii\n1 2 3\n",
         "count.pcd:6: field 'x': SIZE 4 or COUNT 11111111111111111 out of range"},
        {"count_int.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 4294967297 1 1\nWIDTH 1\nDATA ascii\n1 2 3\n",
         "count_int.pcd:6: field 'x': SIZE 4 or COUNT 4294967297 out of range"},
        {"count_line.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 100000000 1 1\nWIDTH 1\nDATA ascii\n1 2 3\n",
         "count_line.pcd:7: expected 100000002 values, found 3"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.file);
        write_text(dir / c.file, c.content);
        const std::filesystem::path path = dir / c.file;
        const std::string message =
            error_of([&] { path.extension() == ".pcd" ? read_pcd(path) : read_ply(path); });
        EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    }
}

// Found by the fuzzer (tests/fuzz): a color channel stored as a float NaN was cast to a byte
// (undefined behaviour). A color that is no number is black, as a remission that is none is 0;
// PCL's packed rgb is taken from its bits whatever its type says.
TEST(RecordedScans, AColorThatIsNoNumberIsBlack) {
    const auto dir = testing::temp_dir("recorded_nan_color");
    const float nan = std::numeric_limits<float>::quiet_NaN(), xyz[3] = {1, 2, 3}, rgb[3] = {nan, 200.0f, 1e30f};
    std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                      "property float z\nproperty float red\nproperty float green\nproperty float blue\nend_header\n";
    ply.append(reinterpret_cast<const char*>(xyz), 12).append(reinterpret_cast<const char*>(rgb), 12);
    write_text(dir / "nan.ply", ply);
    const RecordedScan scan = read_ply(dir / "nan.ply");
    ASSERT_EQ(scan.colors.size(), 1u);
    EXPECT_EQ(scan.colors[0], (Rgb8{0, 200, 255}));
    const double packed = 1e300;  // an rgb field 8 bytes wide: its value, where it is a 32-bit one
    std::string pcd = "FIELDS x y z rgb\nSIZE 4 4 4 8\nTYPE F F F F\nWIDTH 1\nDATA binary\n";
    pcd.append(reinterpret_cast<const char*>(xyz), 12).append(reinterpret_cast<const char*>(&packed), 8);
    write_text(dir / "wide.pcd", pcd);
    EXPECT_EQ(read_pcd(dir / "wide.pcd").colors.at(0), (Rgb8{0, 0, 0}));
}

// Only regular files are read: a FIFO blocked the reader forever, a directory or a loop of
// symbolic links named as a scan or a pose ended in std::bad_alloc or a filesystem_error. A
// folder's listing keeps such a name, so that reading it says what it is.
TEST(RecordedScans, OnlyRegularFilesAreRead) {
    const auto dir = testing::temp_dir("recorded_special");
    std::filesystem::create_directory(dir / "folder.ply");
    ASSERT_EQ(::mkfifo((dir / "fifo.pcd").c_str(), 0600), 0);
    std::filesystem::create_symlink("loop.pcd", dir / "loop.pcd");
    EXPECT_NE(error_of([&] { read_ply(dir / "folder.ply"); }).find("folder.ply: a directory, not a file"),
              std::string::npos);
    EXPECT_NE(error_of([&] { read_pcd(dir / "fifo.pcd"); }).find("fifo.pcd: not a regular file (a FIFO"),
              std::string::npos);
    EXPECT_NE(error_of([&] { read_pcd(dir / "loop.pcd"); }).find("loop.pcd: cannot open the file: a loop of symbolic links"),
              std::string::npos);
    // A 3DTK scan whose pose is a FIFO, then a loop.
    write_text(dir / "scan000.3d", "100 0 0\n0 0 100\n");
    ASSERT_EQ(::mkfifo((dir / "scan000.pose").c_str(), 0600), 0);
    EXPECT_NE(error_of([&] { read_3dtk_scan(dir / "scan000.3d"); }).find("scan000.pose: not a regular file"),
              std::string::npos);
    std::filesystem::remove(dir / "scan000.pose");
    std::filesystem::create_symlink("scan000.pose", dir / "scan000.pose");
    EXPECT_NE(error_of([&] { read_3dtk_scan(dir / "scan000.3d"); }).find("scan000.pose: cannot open the file: a loop"),
              std::string::npos);
    const std::vector<std::filesystem::path> listed = list_recorded_scans(dir, RecordedFormat::Pcd);
    ASSERT_EQ(listed.size(), 2u);
    EXPECT_EQ(listed[0].filename(), "fifo.pcd");
    EXPECT_EQ(listed[1].filename(), "loop.pcd");
}

}  // namespace
}  // namespace nbv::drivers
