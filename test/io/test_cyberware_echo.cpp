/** \file test_cyberware_echo.cpp
 * \brief Cyberware echo reader: synthetic files (cylindrical, Cartesian, window, voids, every
 *        bad-input case) and the real fran_cut scan against VTK's triangulation fran.g.
 */
#include "byu_reader.h"
#include "echo_test_file.h"

#include <pcl_simplex/io/cyberware_echo.h>
#include <pcl_simplex/io/cyberware_echo_cloud.h>

#include <pcl/kdtree/kdtree_flann.h>

#include <pcl/common/point_tests.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>

using pcl_simplex::io::EchoRangeImage;
using pcl_simplex::io::EchoReadOptions;
using pcl_simplex::io::EchoSpace;
using pcl_simplex::io::FileError;
using pcl_simplex::io::FormatError;
using pcl_simplex::test::EchoFileBuilder;
using pcl_simplex::test::smallCylindricalEcho;

namespace fs = std::filesystem;

namespace {

EchoRangeImage
parse(const std::string& bytes, bool crop = false)
{
  EchoReadOptions options;
  options.crop_to_window = crop;
  return pcl_simplex::io::parseEcho(
      reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), options);
}

/** Parses \a bytes, expects a FormatError, returns its message. */
std::string
formatErrorOf(const std::string& bytes)
{
  try {
    parse(bytes);
  }
  catch (const FormatError& e) {
    return e.what();
  }
  catch (const std::exception& e) {
    return std::string("unexpected exception type: ") + e.what();
  }
  return "no exception";
}

#define EXPECT_ERROR_CONTAINS(bytes, text)                                                  \
  do {                                                                                      \
    const std::string message_ = formatErrorOf(bytes);                                      \
    EXPECT_NE(message_.find(text), std::string::npos)                                       \
        << "message: '" << message_ << "' expected to contain '" << (text) << "'";         \
  } while (0)

/** Coordinates of (lt, lg) written out from the format rules, independent of the reader. */
struct Expected
{
  double x, y, z;
};

Expected
expectedCylindrical(int lt, int lg, double value, int rshift, double lt_incr_um,
                    double lg_incr_urad, int lt_min, int lg_min, int nlt)
{
  const double r = value * std::pow(2.0, rshift) * 1e-6;
  const double theta = (lg - lg_min) * lg_incr_urad * 1e-6;
  const double y = (lt - lt_min) * lt_incr_um * 1e-6 - (nlt / 2) * lt_incr_um * 1e-6;
  return {r * std::sin(theta), y, -r * std::cos(theta)};
}

std::string
sharedData(const std::string& relative)
{
  return std::string(PCL_SIMPLEX_SHARED_DATA_DIR) + "/" + relative;
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Synthetic, valid
// ---------------------------------------------------------------------------------------------

TEST(CyberwareEcho, ParsesHeaderKeys)
{
  const auto h = parse(smallCylindricalEcho().bytes()).header;
  EXPECT_EQ(h.name, "synthetic");
  EXPECT_EQ(h.date, "today");
  EXPECT_EQ(h.space, EchoSpace::CYLINDRICAL);
  EXPECT_EQ(h.nlt, 6);
  EXPECT_EQ(h.nlg, 8);
  EXPECT_EQ(h.lt_incr, 1000);
  EXPECT_EQ(h.lg_incr, 785398);
  EXPECT_EQ(h.lt_min, 1);
  EXPECT_EQ(h.lt_max, 4);
  EXPECT_EQ(h.lg_min, 2);
  EXPECT_EQ(h.lg_max, 6);
  EXPECT_EQ(h.rshift, 2);
  EXPECT_TRUE(h.filled);
  EXPECT_FALSE(h.smoothed);
  EXPECT_EQ(h.entries.size(), smallCylindricalEcho().keys.size());
  EXPECT_EQ(h.data_offset, smallCylindricalEcho().header().size());
  EXPECT_EQ(h.trailing_bytes, 0u);
}

TEST(CyberwareEcho, FullGridCylindricalValuesAndVoids)
{
  EchoFileBuilder b = smallCylindricalEcho();
  const EchoRangeImage image = parse(b.bytes());
  ASSERT_EQ(image.rows, 6);
  ASSERT_EQ(image.cols, 8);
  EXPECT_EQ(image.first_lt, 0);
  EXPECT_EQ(image.first_lg, 0);
  EXPECT_EQ(image.valid_count, 48u - 2u);
  for (int lt = 0; lt < 6; ++lt)
    for (int lg = 0; lg < 8; ++lg) {
      const auto& s = image.at(lt, lg);
      if (b.value(lt, lg) == -32768) {
        EXPECT_FALSE(s.valid()) << lt << "," << lg;
        EXPECT_TRUE(std::isnan(s.x) && std::isnan(s.y) && std::isnan(s.z));
        continue;
      }
      ASSERT_TRUE(s.valid()) << lt << "," << lg;
      const Expected e = expectedCylindrical(lt, lg, b.value(lt, lg), 2, 1000, 785398, 1, 2, 6);
      EXPECT_NEAR(s.radius, b.value(lt, lg) * 4e-6, 1e-15);
      EXPECT_NEAR(s.x, e.x, 1e-12);
      EXPECT_NEAR(s.y, e.y, 1e-12);
      EXPECT_NEAR(s.z, e.z, 1e-12);
      EXPECT_NEAR(std::hypot(s.x, s.z), s.radius, 1e-12); // on the cylinder around y
    }
}

TEST(CyberwareEcho, TableIsBigEndian)
{
  EchoFileBuilder b = smallCylindricalEcho();
  b.value(3, 2) = 0x0102; // little-endian reading would give 0x0201
  const auto image = parse(b.bytes());
  EXPECT_DOUBLE_EQ(image.at(3, 2).radius, 258.0 * 4.0 * 1e-6);
}

TEST(CyberwareEcho, NegativeValueOtherThanVoidIsKept)
{
  EchoFileBuilder b = smallCylindricalEcho();
  b.value(3, 2) = -32767;
  const auto image = parse(b.bytes());
  ASSERT_TRUE(image.at(3, 2).valid());
  EXPECT_DOUBLE_EQ(image.at(3, 2).radius, -32767.0 * 4.0 * 1e-6);
}

TEST(CyberwareEcho, WindowCropKeepsWindowAndVoids)
{
  EchoFileBuilder b = smallCylindricalEcho();
  const EchoRangeImage full = parse(b.bytes(), false);
  const EchoRangeImage win = parse(b.bytes(), true);
  ASSERT_EQ(win.rows, 4); // LT 1..4
  ASSERT_EQ(win.cols, 5); // LG 2..6
  EXPECT_EQ(win.first_lt, 1);
  EXPECT_EQ(win.first_lg, 2);
  EXPECT_EQ(win.valid_count, 20u - 1u); // the (2, 3) void is inside, (0, 0) outside
  for (int row = 0; row < win.rows; ++row)
    for (int col = 0; col < win.cols; ++col) {
      const auto& w = win.at(row, col);
      const auto& f = full.at(row + 1, col + 2);
      ASSERT_EQ(w.valid(), f.valid());
      if (!w.valid())
        continue;
      EXPECT_EQ(w.x, f.x); // same coordinates whether cropped or not
      EXPECT_EQ(w.y, f.y);
      EXPECT_EQ(w.z, f.z);
    }
  EXPECT_FALSE(win.at(1, 1).valid()); // (lt 2, lg 3)
  // theta = 0 at LGMIN, y = -(NLT/2) LTINCR at LTMIN (VTK's convention).
  EXPECT_NEAR(win.at(0, 0).x, 0.0, 1e-15);
  EXPECT_NEAR(win.at(0, 0).y, -3e-3, 1e-15);
  EXPECT_NEAR(win.at(0, 0).z, -win.at(0, 0).radius, 1e-15);
}

TEST(CyberwareEcho, MissingWindowKeysMeanFullGrid)
{
  EchoFileBuilder b = smallCylindricalEcho();
  b.erase("LTMIN").erase("LTMAX").erase("LGMIN").erase("LGMAX");
  const auto win = parse(b.bytes(), true);
  EXPECT_EQ(win.header.lt_min, 0);
  EXPECT_EQ(win.header.lt_max, 5);
  EXPECT_EQ(win.header.lg_min, 0);
  EXPECT_EQ(win.header.lg_max, 7); // not VTK's "lgmin = nlg - 1" slip
  EXPECT_EQ(win.rows, 6);
  EXPECT_EQ(win.cols, 8);
  EXPECT_EQ(win.valid_count, 46u);
}

TEST(CyberwareEcho, CartesianSpace)
{
  EchoFileBuilder b = smallCylindricalEcho();
  b.set("SPACE", "CARTESIAN").set("LGINCR", "500"); // 0.5 mm along x
  const auto image = parse(b.bytes(), true);
  ASSERT_EQ(image.header.space, EchoSpace::CARTESIAN);
  ASSERT_EQ(image.rows, 4);
  ASSERT_EQ(image.cols, 5);
  EXPECT_EQ(image.valid_count, 19u);
  for (int row = 0; row < image.rows; ++row)
    for (int col = 0; col < image.cols; ++col) {
      const int lt = row + 1;
      const int lg = col + 2;
      const auto& s = image.at(row, col);
      if (b.value(lt, lg) == -32768) {
        EXPECT_FALSE(s.valid());
        continue;
      }
      EXPECT_NEAR(s.x, (lg - 2) * 500e-6 - (8 / 2) * 500e-6, 1e-15);
      EXPECT_NEAR(s.y, (lt - 1) * 1000e-6 - (6 / 2) * 1000e-6, 1e-15);
      EXPECT_NEAR(s.z, b.value(lt, lg) * 4e-6, 1e-15);
    }
  const auto origin = pcl_simplex::io::echoSensorOrigin(image);
  EXPECT_NEAR(origin[0], 0.5 * (image.at(0, 0).x + image.at(0, 4).x), 1e-15);
  EXPECT_NEAR(origin[1], 0.5 * (image.at(0, 0).y + image.at(3, 0).y), 1e-15);
  EXPECT_EQ(origin[2], 0.0);
}

TEST(CyberwareEcho, CrlfLinesAndTrailingBytesAccepted)
{
  EchoFileBuilder b = smallCylindricalEcho();
  std::string bytes = b.bytes();
  const auto reference = parse(bytes);
  std::string crlf = b.magic + "\r\n";
  for (const auto& kv : b.keys)
    crlf += kv.first + "=" + kv.second + "\r\n";
  crlf += "DATA=\r\n";
  crlf += bytes.substr(b.header().size()) + "xyz";
  const auto image = parse(crlf);
  EXPECT_EQ(image.header.trailing_bytes, 3u);
  EXPECT_EQ(image.valid_count, reference.valid_count);
  EXPECT_EQ(image.at(4, 5).x, reference.at(4, 5).x);
}

TEST(CyberwareEcho, OrganizedCloudFromImage)
{
  EchoFileBuilder b = smallCylindricalEcho();
  const auto image = parse(b.bytes(), true);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl_simplex::io::echoToPointCloud(image, cloud);
  ASSERT_TRUE(cloud.isOrganized());
  EXPECT_EQ(cloud.width, 5u);  // one column per longitude
  EXPECT_EQ(cloud.height, 4u); // one row per latitude
  EXPECT_FALSE(cloud.is_dense);
  std::size_t finite = 0;
  for (int row = 0; row < image.rows; ++row)
    for (int col = 0; col < image.cols; ++col) {
      const pcl::PointXYZ& p = cloud.at(col, row);
      const auto& s = image.at(row, col);
      ASSERT_EQ(pcl::isFinite(p), s.valid());
      if (!s.valid())
        continue;
      ++finite;
      EXPECT_FLOAT_EQ(p.x, static_cast<float>(s.x));
      EXPECT_FLOAT_EQ(p.y, static_cast<float>(s.y));
      EXPECT_FLOAT_EQ(p.z, static_cast<float>(s.z));
    }
  EXPECT_EQ(finite, image.valid_count);
  // Sensor on the cylinder axis (x = z = 0), at mid-height of the rows.
  EXPECT_EQ(cloud.sensor_origin_[0], 0.0f);
  EXPECT_EQ(cloud.sensor_origin_[2], 0.0f);
  EXPECT_NEAR(cloud.sensor_origin_[1], 0.5f * (cloud.at(0, 0).y + cloud.at(0, 3).y), 1e-7);
}

TEST(CyberwareEcho, ReadFileAndMissingFile)
{
  const fs::path dir =
      fs::temp_directory_path() / ("pcl_simplex_echo_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string good = (dir / "good.echo").string();
  const std::string bad = (dir / "bad.echo").string();
  pcl_simplex::test::writeFile(good, smallCylindricalEcho().bytes());
  pcl_simplex::test::writeFile(bad, "hello\n");

  pcl::PointCloud<pcl::PointXYZ> cloud;
  EchoReadOptions crop;
  crop.crop_to_window = true;
  pcl_simplex::io::loadCyberwareEchoFile(good, cloud, crop);
  EXPECT_EQ(cloud.width * cloud.height, 20u);

  try {
    pcl_simplex::io::readEchoFile(bad);
    ADD_FAILURE() << "no exception";
  }
  catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Cyberware Digitizer Data"), std::string::npos);
  }
  const std::string missing = (dir / "missing.echo").string();
  try {
    pcl_simplex::io::readEchoFile(missing);
    ADD_FAILURE() << "no exception";
  }
  catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  EXPECT_THROW(pcl_simplex::io::readEchoFile(dir.string()), FileError); // a folder
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// Synthetic, bad input: each case throws FormatError naming the problem
// ---------------------------------------------------------------------------------------------

TEST(CyberwareEchoBadInput, EmptyInput)
{
  EXPECT_ERROR_CONTAINS(std::string(), "empty input");
}

TEST(CyberwareEchoBadInput, WrongMagic)
{
  EchoFileBuilder b = smallCylindricalEcho();
  b.magic = "Cyberware Digitiser Data";
  EXPECT_ERROR_CONTAINS(b.bytes(), "first line is 'Cyberware Digitiser Data'");
  EXPECT_ERROR_CONTAINS(b.bytes(), "expected 'Cyberware Digitizer Data'");
  b.magic = "Cyberware Digitizer Data extra";
  EXPECT_ERROR_CONTAINS(b.bytes(), "not a Cyberware echo file");
  EXPECT_ERROR_CONTAINS(std::string("\x01\x02\x03", 3), "first line is '\\x01\\x02\\x03'");
}

// Issue 16.9: the right first line at the end of the input was quoted as the wrong one
// ("first line is 'Cyberware Digitizer Data' (expected 'Cyberware Digitizer Data')").
TEST(CyberwareEchoBadInput, MagicLineWithoutNewline)
{
  EXPECT_ERROR_CONTAINS(std::string("Cyberware Digitizer Data"),
                        "the first line 'Cyberware Digitizer Data' is not followed by a newline: the input ends "
                        "after 24 bytes");
  EXPECT_ERROR_CONTAINS(std::string("Cyberware Digitizer Data\r"), "is not followed by a newline");
  EXPECT_ERROR_CONTAINS(std::string("Cyberware Digitizer Data \nNAME=x\n"),
                        "first line is 'Cyberware Digitizer Data ' (trailing white space) (expected");
  for (const char* bytes : {"Cyberware Digitizer Data", "Cyberware Digitizer Data \n"})
    EXPECT_EQ(formatErrorOf(bytes).find("is 'Cyberware Digitizer Data' (expected"), std::string::npos)
        << formatErrorOf(bytes);
}

TEST(CyberwareEchoBadInput, OldBinaryHeader)
{
  std::string bytes(200, '\0');
  bytes[7] = 122; // data offset 122, MSB first, at bytes 4..7
  EXPECT_ERROR_CONTAINS(bytes, "old binary-struct header (data offset 122) is not supported");
}

TEST(CyberwareEchoBadInput, MissingRequiredKey)
{
  for (const char* key : {"NLT", "NLG", "LTINCR", "LGINCR", "RSHIFT", "LGSHIFT"}) {
    EchoFileBuilder b = smallCylindricalEcho();
    b.erase(key);
    EXPECT_ERROR_CONTAINS(b.bytes(), std::string("missing required header key '") + key + "'");
  }
}

TEST(CyberwareEchoBadInput, NonIntegerValues)
{
  EchoFileBuilder b = smallCylindricalEcho();
  b.set("NLT", "six");
  EXPECT_ERROR_CONTAINS(b.bytes(), "NLT='six' is not an integer");
  b = smallCylindricalEcho();
  b.set("LTINCR", "1000.5");
  EXPECT_ERROR_CONTAINS(b.bytes(), "LTINCR='1000.5' is not an integer");
  b = smallCylindricalEcho();
  b.set("RSHIFT", "");
  EXPECT_ERROR_CONTAINS(b.bytes(), "RSHIFT='' is not an integer");
  b = smallCylindricalEcho();
  b.set("NLG", "99999999999999999999999");
  EXPECT_ERROR_CONTAINS(b.bytes(), "is not an integer");
}

TEST(CyberwareEchoBadInput, AbsurdGridSize)
{
  for (const char* v : {"0", "-3", "40000"}) {
    EchoFileBuilder b = smallCylindricalEcho();
    b.set("NLT", v);
    EXPECT_ERROR_CONTAINS(b.bytes(), std::string("NLT=") + v + " out of range (expected 1..32767)");
    b = smallCylindricalEcho();
    b.set("NLG", v);
    EXPECT_ERROR_CONTAINS(b.bytes(), std::string("NLG=") + v + " out of range (expected 1..32767)");
  }
  for (const char* key : {"LTINCR", "LGINCR"}) {
    EchoFileBuilder b = smallCylindricalEcho();
    b.set(key, "0");
    EXPECT_ERROR_CONTAINS(b.bytes(), std::string(key) + "=0 out of range");
  }
}

TEST(CyberwareEchoBadInput, HugeDeclaredGridNeverAllocated)
{
  // 32767 x 32767 cells would be 2 GiB of table (and much more decoded); the file has 96 bytes.
  EchoFileBuilder b = smallCylindricalEcho();
  b.set("NLT", "32767").set("NLG", "32767");
  const std::string message = formatErrorOf(b.bytes());
  EXPECT_NE(message.find("truncated table: NLT x NLG = 32767 x 32767 needs 2147352578 bytes"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("only 96 follow"), std::string::npos) << message;
}

TEST(CyberwareEchoBadInput, TruncatedTable)
{
  std::string bytes = smallCylindricalEcho().bytes();
  bytes.pop_back();
  EXPECT_ERROR_CONTAINS(bytes, "truncated table: NLT x NLG = 6 x 8 needs 96 bytes after DATA=, "
                               "but only 95 follow");
}

TEST(CyberwareEchoBadInput, EveryPrefixOfAValidFileIsRejected)
{
  const std::string bytes = smallCylindricalEcho().bytes();
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::string message = formatErrorOf(bytes.substr(0, n));
    EXPECT_EQ(message.find("no exception"), std::string::npos) << "prefix " << n;
    EXPECT_EQ(message.find("unexpected exception"), std::string::npos) << message;
  }
}

TEST(CyberwareEchoBadInput, HeaderWithoutData)
{
  EchoFileBuilder b = smallCylindricalEcho();
  EXPECT_ERROR_CONTAINS(b.header().substr(0, b.header().size() - 6), // drop "DATA=\n"
                        "without a 'DATA=' line");
  b.data_line = "DATA=1";
  EXPECT_ERROR_CONTAINS(b.bytes(), "expected 'DATA=' followed directly by a newline");
}

TEST(CyberwareEchoBadInput, HeaderLongerThanLimit)
{
  EchoFileBuilder b = smallCylindricalEcho();
  b.set("NAME", std::string(5000, 'x'));
  EXPECT_ERROR_CONTAINS(b.bytes(), "no 'DATA=' line within the first 4096 bytes");
}

TEST(CyberwareEchoBadInput, MalformedHeaderLine)
{
  EchoFileBuilder b = smallCylindricalEcho();
  b.keys.insert(b.keys.begin() + 2, {"just text", ""});
  // The builder writes "just text=" -> invalid key; a line without '=' is tested below.
  EXPECT_ERROR_CONTAINS(b.bytes(), "invalid key 'just text'");
  const std::string no_equal = b.magic + "\nNLT=6\nhello world\nDATA=\n";
  EXPECT_ERROR_CONTAINS(no_equal, "header line 3 'hello world' is not KEY=value");
}

TEST(CyberwareEchoBadInput, WindowOutsideGrid)
{
  EchoFileBuilder b = smallCylindricalEcho();
  b.set("LTMAX", "6");
  EXPECT_ERROR_CONTAINS(b.bytes(), "LTMAX=6 out of range (expected 0..NLT-1=5)");
  b = smallCylindricalEcho();
  b.set("LGMIN", "-1");
  EXPECT_ERROR_CONTAINS(b.bytes(), "LGMIN=-1 out of range (expected 0..NLG-1=7)");
  b = smallCylindricalEcho();
  b.set("LTMIN", "4").set("LTMAX", "2");
  EXPECT_ERROR_CONTAINS(b.bytes(), "empty data window: LTMIN=4 > LTMAX=2");
}

TEST(CyberwareEchoBadInput, UnsupportedSpaceAndShift)
{
  EchoFileBuilder b = smallCylindricalEcho();
  b.set("SPACE", "BILATERAL");
  EXPECT_ERROR_CONTAINS(b.bytes(), "SPACE=BILATERAL is not supported");
  b.set("SPACE", "SPHERICAL");
  EXPECT_ERROR_CONTAINS(b.bytes(), "SPACE='SPHERICAL' is unknown (expected CYLINDRICAL or CARTESIAN)");
  b = smallCylindricalEcho();
  b.set("RSHIFT", "17");
  EXPECT_ERROR_CONTAINS(b.bytes(), "RSHIFT=17 out of range (expected 0..16)");
}

// ---------------------------------------------------------------------------------------------
// Real data: fran_cut (Cyberware) against fran.g (VTK's triangulation of it)
// ---------------------------------------------------------------------------------------------

class FranCut : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    echo_ = sharedData("cyberware_fran/fran_cut");
    byu_ = sharedData("cyberware_fran/fran.g");
    if (!fs::exists(echo_) || !fs::exists(byu_))
      GTEST_SKIP() << "shared data not found (" << echo_ << "); set PCL_SIMPLEX_SHARED_DATA_DIR";
  }
  std::string echo_;
  std::string byu_;
};

TEST_F(FranCut, HeaderAndCounts)
{
  const auto full = pcl_simplex::io::readEchoFile(echo_);
  const auto& h = full.header;
  EXPECT_EQ(h.nlt, 512);
  EXPECT_EQ(h.nlg, 512);
  EXPECT_EQ(h.lt_incr, 800);
  EXPECT_EQ(h.lg_incr, 12272);
  EXPECT_EQ(h.rshift, 3);
  EXPECT_EQ(h.lt_min, 119);
  EXPECT_EQ(h.lt_max, 314);
  EXPECT_EQ(h.lg_min, 180);
  EXPECT_EQ(h.lg_max, 314);
  EXPECT_TRUE(h.filled);
  EXPECT_TRUE(h.has_color);
  EXPECT_EQ(h.data_offset, 255u);
  EXPECT_EQ(h.trailing_bytes, 0u);
  EXPECT_EQ(full.rows * full.cols, 512 * 512);
  EXPECT_EQ(512u * 512u - full.valid_count, 146980u); // VOID cells, data README
  const auto win = pcl_simplex::io::readEchoFile(echo_, EchoReadOptions{true});
  EXPECT_EQ(win.rows, 196);
  EXPECT_EQ(win.cols, 135);
  EXPECT_EQ(win.valid_count, 26460u); // FILLED: no void inside the window
  double r_min = 1e9, r_max = -1e9;
  for (const auto& s : win.samples) {
    r_min = std::min(r_min, s.radius);
    r_max = std::max(r_max, s.radius);
  }
  EXPECT_GT(r_min, 0.060); // README: radii 60.7 .. 141.2 mm
  EXPECT_LT(r_max, 0.142);
}

TEST_F(FranCut, EveryValidSampleMatchesVtkFranG)
{
  long polygons = 0;
  const auto vertices = pcl_simplex::test::readByuVertices(byu_, &polygons);
  ASSERT_EQ(vertices.size(), 26460u);
  EXPECT_EQ(polygons, 2L * 134 * 195);

  pcl::PointCloud<pcl::PointXYZ>::Ptr reference(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& v : vertices)
    reference->push_back(pcl::PointXYZ(static_cast<float>(v[0]), static_cast<float>(v[1]),
                                       static_cast<float>(v[2])));
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(reference);

  const auto win = pcl_simplex::io::readEchoFile(echo_, EchoReadOptions{true});
  std::vector<int> hits(vertices.size(), 0);
  double max_deviation = 0.0;
  std::size_t checked = 0, same_index = 0;
  pcl::Indices index(1);
  std::vector<float> sqr_distance(1);
  for (int row = 0; row < win.rows; ++row)
    for (int col = 0; col < win.cols; ++col) {
      const auto& s = win.at(row, col);
      if (!s.valid())
        continue;
      const pcl::PointXYZ q(static_cast<float>(s.x), static_cast<float>(s.y),
                            static_cast<float>(s.z));
      ASSERT_EQ(tree.nearestKSearch(q, 1, index, sqr_distance), 1);
      const auto& v = vertices[static_cast<std::size_t>(index[0])];
      const double d = std::sqrt((s.x - v[0]) * (s.x - v[0]) + (s.y - v[1]) * (s.y - v[1]) +
                                 (s.z - v[2]) * (s.z - v[2]));
      max_deviation = std::max(max_deviation, d);
      EXPECT_LE(d, 1e-6) << "lt " << win.first_lt + row << " lg " << win.first_lg + col;
      ++hits[static_cast<std::size_t>(index[0])];
      // VTK writes the window longitude-major: vertex (lg - LGMIN) * nlt_window + (lt - LTMIN).
      if (index[0] == col * win.rows + row)
        ++same_index;
      ++checked;
    }
  EXPECT_EQ(checked, 26460u);
  EXPECT_EQ(same_index, checked);
  EXPECT_EQ(std::count(hits.begin(), hits.end(), 1), static_cast<long>(vertices.size()))
      << "every fran.g vertex is the nearest of exactly one sample";
  RecordProperty("fran_max_deviation_m", std::to_string(max_deviation));
  std::printf("[ fran_cut ] %zu samples, max deviation from fran.g = %.3g m\n", checked,
              max_deviation);
}

TEST_F(FranCut, OrganizedCloud)
{
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl_simplex::io::loadCyberwareEchoFile(echo_, cloud, EchoReadOptions{true});
  EXPECT_EQ(cloud.width, 135u);
  EXPECT_EQ(cloud.height, 196u);
  EXPECT_FALSE(cloud.is_dense);
  EXPECT_EQ(std::count_if(cloud.begin(), cloud.end(),
                          [](const pcl::PointXYZ& p) { return pcl::isFinite(p); }),
            26460);
  EXPECT_EQ(cloud.sensor_origin_[0], 0.0f);
  EXPECT_EQ(cloud.sensor_origin_[2], 0.0f);
  // Rows run along +y (the axis), columns around it.
  EXPECT_LT(cloud.at(0, 0).y, cloud.at(0, 195).y);
  EXPECT_NEAR(cloud.at(0, 1).y - cloud.at(0, 0).y, 800e-6, 1e-7);

  pcl::PointCloud<pcl::PointXYZ> full;
  pcl_simplex::io::loadCyberwareEchoFile(echo_, full);
  EXPECT_EQ(full.width, 512u);
  EXPECT_EQ(full.height, 512u);
  // The window cell (lt 119, lg 180) is the same point in both clouds.
  EXPECT_EQ(full.at(180, 119).x, cloud.at(0, 0).x);
  EXPECT_EQ(full.at(180, 119).y, cloud.at(0, 0).y);
  EXPECT_EQ(full.at(180, 119).z, cloud.at(0, 0).z);
}
