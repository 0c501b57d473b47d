// The tools' command-line layer (PCL-free): the option table, the output-path checks and the
// clean-up on interruption.
#include "interrupt.h"
#include "options.h"
#include "tool_paths.h"
#include "tool_test_util.h"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using pcl_simplex::tools::OptionTable;
using pcl_simplex::tools::Range;

namespace {

/** A table like a tool's, with every kind of option. */
struct Fixture
{
  int vertices = 500;
  long long seed = 1;
  double alpha = 0.3, outliers = 3.0, noise = 0.0;
  std::vector<int> size{800, 800};
  std::vector<double> view{0.6, 0.35, 1.0};
  std::string init;
  std::vector<std::string> clouds;
  bool quiet = false;
  OptionTable table{"input.pcd output.ply", "Fits a mesh."};
  std::vector<std::string> files;
  std::string error;

  Fixture()
  {
    table.integer("-vertices", vertices, Range::closed(20, 5000000), "N", "vertices of the initial sphere")
      .integer("-seed", seed, Range::closed(0, 4294967295.0), "S", "random seed")
      .real("-alpha", alpha, Range::openLow(0, 1), "A", "internal-force gain")
      .real("-outliers", outliers, Range::openLow(1, 1e6).orZero(), "F", "isolated-point factor")
      .real("-noise", noise, Range::openHigh(0, 1), "F", "noise")
      .integers("-size", size, 2, Range::closed(16, 16384), "W,H", "pixels")
      .reals("-view", view, 3, Range(), "x,y,z", "direction")
      .text("-init", init, "mesh", "initial mesh")
      .defaultText("sphere")
      .texts("-cloud", clouds, "file", "also this cloud")
      .flag("-quiet", quiet, "no progress bar")
      .positionals(2, 2)
      .note("Exit codes: 0 ok, 1 bad arguments.");
  }

  OptionTable::Status
  parse(std::vector<std::string> words)
  {
    words.insert(words.begin(), "tool");
    std::vector<const char*> argv;
    for (const auto& w : words)
      argv.push_back(w.c_str());
    return table.parse(static_cast<int>(argv.size()), argv.data(), files, error);
  }

  /** Parses "in.pcd out.ply" plus words; expects an error containing text. */
  void
  expectError(std::vector<std::string> words, const std::string& text)
  {
    words.insert(words.begin(), {"in.pcd", "out.ply"});
    EXPECT_EQ(parse(words), OptionTable::Status::Error) << text;
    EXPECT_NE(error.find(text), std::string::npos) << "error: " << error << "\nexpected: " << text;
  }
};

} // namespace

TEST(OptionTable, ParsesEveryKind)
{
  Fixture f;
  ASSERT_EQ(f.parse({"in.pcd", "-vertices", "+2000", "-alpha", "1e-1", "out.ply", "-size", "100,200", "-view",
                     "-1,0,2.5", "-init", "m.ply", "-cloud", "a.pcd", "-cloud", "b.pcd", "-quiet", "-outliers", "0",
                     "-seed", "4294967295"}),
            OptionTable::Status::Ok)
    << f.error;
  EXPECT_EQ(f.files, (std::vector<std::string>{"in.pcd", "out.ply"}));
  EXPECT_EQ(f.vertices, 2000);
  EXPECT_DOUBLE_EQ(f.alpha, 0.1);
  EXPECT_EQ(f.size, (std::vector<int>{100, 200}));
  EXPECT_EQ(f.view, (std::vector<double>{-1, 0, 2.5}));
  EXPECT_EQ(f.init, "m.ply");
  EXPECT_EQ(f.clouds, (std::vector<std::string>{"a.pcd", "b.pcd"}));
  EXPECT_TRUE(f.quiet);
  EXPECT_EQ(f.outliers, 0.0);
  EXPECT_EQ(f.seed, 4294967295LL);
  EXPECT_TRUE(f.table.given("-alpha"));
  EXPECT_FALSE(f.table.given("-noise"));
  EXPECT_DOUBLE_EQ(f.noise, 0.0); // untouched default
}

TEST(OptionTable, IntegersMustBeIntegers)
{
  Fixture f;
  f.expectError({"-vertices", "20.9"}, "-vertices 20.9: not an integer (expected an integer 20 to 5000000)");
  f.expectError({"-vertices", "1e3"}, "-vertices 1e3: not an integer");
  f.expectError({"-vertices", "1e12"}, "-vertices 1e12: not an integer");
  f.expectError({"-vertices", "inf"}, "-vertices inf: not an integer");
  f.expectError({"-vertices", "abc"}, "-vertices abc: not an integer");
  f.expectError({"-vertices", ""}, "-vertices : not an integer");
  f.expectError({"-vertices", " 5"}, "not an integer");
  // Overflow and out of range are refused before any conversion to int.
  f.expectError({"-vertices", "99999999999999999999"}, "-vertices 99999999999999999999: out of range");
  f.expectError({"-vertices", "3000000000"}, "-vertices 3000000000: out of range (expected an integer 20 to 5000000)");
  f.expectError({"-vertices", "5000001"}, "out of range");
  f.expectError({"-vertices", "19"}, "out of range");
  f.expectError({"-seed", "-1"}, "-seed -1: out of range (expected an integer 0 to 4294967295)");
  EXPECT_EQ(f.vertices, 500);
}

TEST(OptionTable, RealsAreFiniteAndInRange)
{
  Fixture f;
  f.expectError({"-alpha", "0"}, "-alpha 0: out of range (expected a number in (0, 1])");
  f.expectError({"-alpha", "1.0001"}, "out of range");
  f.expectError({"-alpha", "inf"}, "-alpha inf: not a finite number");
  f.expectError({"-alpha", "nan"}, "not a finite number");
  f.expectError({"-alpha", "1e400"}, "not a finite number");
  f.expectError({"-alpha", "0.5x"}, "not a finite number");
  f.expectError({"-alpha", "0x1"}, "not a finite number");
  f.expectError({"-noise", "1"}, "-noise 1: out of range (expected a number in [0, 1))");
  f.expectError({"-noise", "abc"}, "-noise abc: not a finite number");
  f.expectError({"-outliers", "0.5"}, "(expected 0 (off) or a number in (1, 1000000])");
  EXPECT_EQ(f.parse({"in.pcd", "out.ply", "-alpha", "1"}), OptionTable::Status::Ok) << f.error;
}

TEST(OptionTable, ListsHaveTheirCountAndRange)
{
  Fixture f;
  f.expectError({"-size", "100,abc"}, "-size abc: not an integer");
  f.expectError({"-size", "10,100"}, "-size 10: out of range (expected an integer 16 to 16384) in '10,100'");
  f.expectError({"-size", "100,20000"}, "-size 20000: out of range");
  f.expectError({"-size", "100"}, "-size 100: expected 2 comma-separated integers (W,H), got 1");
  f.expectError({"-size", "100,200,"}, "got 3");
  f.expectError({"-view", "1,2,inf"}, "-view inf: not a finite number");
}

TEST(OptionTable, ArgumentErrors)
{
  Fixture f;
  f.expectError({"-bogus", "1"}, "unknown option '-bogus'; -h lists the options");
  f.expectError({"--quiet"}, "unknown option '--quiet' (did you mean -quiet?)");
  f.expectError({"-alpha"}, "option -alpha needs a value (A)");
  f.expectError({"-alpha", "0.2", "-alpha", "0.3"}, "option -alpha is given twice");
  f.expectError({"-init", ""}, "-init needs a non-empty mesh");
  // The value of an option is the next word, even with a leading '-'.
  f.expectError({"-noise", "-quiet"}, "-noise -quiet: not a finite number");
  f.expectError({"-noise", "-0.1"}, "-noise -0.1: out of range");
  EXPECT_EQ(f.parse({"in.pcd"}), OptionTable::Status::Error);
  EXPECT_NE(f.error.find("expected 2 file arguments (input.pcd output.ply), got 1: 'in.pcd'"), std::string::npos)
    << f.error;
  EXPECT_EQ(f.parse({"a", "b", "c"}), OptionTable::Status::Error);
  EXPECT_NE(f.error.find("got 3: 'a' 'b' 'c'"), std::string::npos) << f.error;
}

TEST(OptionTable, HelpWinsAndListsEveryOption)
{
  Fixture f;
  EXPECT_EQ(f.parse({"-bogus", "-h"}), OptionTable::Status::Help);
  EXPECT_EQ(f.parse({"--help"}), OptionTable::Status::Help);
  const std::string help = f.table.help("tool");
  for (const char* text : {"Syntax is: tool input.pcd output.ply <options>", "Fits a mesh.",
                           "-vertices N", "vertices of the initial sphere (20 to 5000000; default: 500)",
                           "-alpha A", "((0, 1]; default: 0.3)", "(0 (off) or (1, 1000000]; default: 3)",
                           "-size W,H", "(each 16 to 16384; default: 800,800)", "-view x,y,z", "default: 0.6,0.35,1",
                           "-init mesh", "(default: sphere)", "-cloud file", "repeatable", "-quiet",
                           "(default: off)", "-h ", "print this help", "Exit codes: 0 ok, 1 bad arguments."})
    EXPECT_NE(help.find(text), std::string::npos) << text << "\n" << help;
}

TEST(OptionTable, OptionalPositionals)
{
  int n = 6;
  OptionTable table("[echo_file]");
  table.integer("-n", n, Range::atLeast(1), "N", "subdivisions").positionals(0, 1);
  std::vector<std::string> files;
  std::string error;
  const char* none[] = {"tool"};
  EXPECT_EQ(table.parse(1, none, files, error), OptionTable::Status::Ok);
  const char* two[] = {"tool", "a", "b"};
  EXPECT_EQ(table.parse(3, two, files, error), OptionTable::Status::Error);
  EXPECT_NE(error.find("expected 0 to 1 file arguments"), std::string::npos) << error;
  const char* small[] = {"tool", "-n", "0"};
  EXPECT_EQ(table.parse(3, small, files, error), OptionTable::Status::Error);
  EXPECT_NE(error.find("-n 0: out of range (expected an integer >= 1)"), std::string::npos) << error;
  EXPECT_NE(table.help("tool").find("(>= 1; default: 6)"), std::string::npos) << table.help("tool");
}

// ---------------------------------------------------------------------------------------------
// Output paths
// ---------------------------------------------------------------------------------------------

class OutputPaths : public pcl_simplex::test::ToolDir
{
protected:
  void
  SetUp() override
  {
    ToolDir::SetUp();
    input_ = path("a.pcd");
    std::ofstream(input_) << "x";
  }
  std::string input_;
};

TEST_F(OutputPaths, SamePathSeesThroughSpellings)
{
  EXPECT_TRUE(pcl_simplex::tools::samePath(input_, (dir_ / "." / "a.pcd").string()));
  EXPECT_TRUE(pcl_simplex::tools::samePath(input_, (dir_ / "sub" / ".." / "a.pcd").string()));
  fs::create_hard_link(input_, dir_ / "link.pcd");
  EXPECT_TRUE(pcl_simplex::tools::samePath(input_, (dir_ / "link.pcd").string()));
  EXPECT_TRUE(pcl_simplex::tools::samePath((dir_ / "new.ply").string(), (dir_ / "./new.ply").string()));
  EXPECT_FALSE(pcl_simplex::tools::samePath(input_, (dir_ / "b.pcd").string()));
  // Relative to the working directory.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_);
  EXPECT_TRUE(pcl_simplex::tools::samePath("./a.pcd", "a.pcd"));
  EXPECT_TRUE(pcl_simplex::tools::samePath("a.pcd", input_));
  fs::current_path(cwd);
}

TEST_F(OutputPaths, OutputFileChecks)
{
  std::string error;
  EXPECT_FALSE(pcl_simplex::tools::checkOutputFile((dir_ / "./a.pcd").string(), {"x.ply", input_}, error));
  EXPECT_NE(error.find("is the input '" + input_ + "': refusing to replace an input"), std::string::npos) << error;
  EXPECT_FALSE(pcl_simplex::tools::checkOutputFile(dir_.string(), {}, error));
  EXPECT_NE(error.find("is a folder"), std::string::npos) << error;
  EXPECT_FALSE(pcl_simplex::tools::checkOutputFile((dir_ / "missing" / "o.ply").string(), {}, error));
  EXPECT_NE(error.find("does not exist"), std::string::npos) << error;
  // A file used as a folder (root ignores permission bits, this cannot be created by anyone).
  EXPECT_FALSE(pcl_simplex::tools::checkOutputFile(input_ + "/o.ply", {}, error, "-reference"));
  EXPECT_NE(error.find("cannot write the -reference"), std::string::npos) << error;
  EXPECT_FALSE(pcl_simplex::tools::checkOutputFile("/proc/pcl_simplex_test.ply", {}, error));
  EXPECT_NE(error.find("cannot create a file in '/proc'"), std::string::npos) << error;
  EXPECT_TRUE(pcl_simplex::tools::checkOutputFile((dir_ / "o.ply").string(), {input_}, error)) << error;
  EXPECT_TRUE(leftovers({"a.pcd"}).empty()); // the probe is gone
  EXPECT_FALSE(pcl_simplex::tools::checkNotAnOutput(input_, {(dir_ / "b" / ".." / "a.pcd").string()}, error));
}

TEST_F(OutputPaths, OutputFolder)
{
  std::string error;
  EXPECT_TRUE(pcl_simplex::tools::prepareOutputFolder((dir_ / "x" / "y").string(), error)) << error;
  EXPECT_TRUE(fs::is_directory(dir_ / "x" / "y"));
  EXPECT_TRUE(fs::is_empty(dir_ / "x" / "y"));
  EXPECT_FALSE(pcl_simplex::tools::prepareOutputFolder(input_, error));
  EXPECT_NE(error.find("cannot create the output folder"), std::string::npos) << error;
  EXPECT_FALSE(pcl_simplex::tools::prepareOutputFolder("/proc/pcl_simplex_test", error));
}

// ---------------------------------------------------------------------------------------------
// Interruption
// ---------------------------------------------------------------------------------------------

namespace {

/** Forks a "tool" that registers file, forks a worker (pid written to pid_file) and waits. */
pid_t
startTool(const std::string& file, const std::string& pid_file)
{
  const pid_t tool = fork();
  if (tool != 0)
    return tool;
  namespace ir = pcl_simplex::tools::interrupt;
  ir::install();
  std::ofstream(file) << "partial";
  ir::addFile(file);
  const pid_t parent = getpid();
  const pid_t worker = fork();
  if (worker == 0) {
    ir::setUpChild(parent);
    for (;;)
      pause();
  }
  ir::addChild(worker);
  std::ofstream(pid_file) << worker;
  for (;;)
    pause();
}

pid_t
readPid(const std::string& pid_file)
{
  pid_t pid = 0;
  pcl_simplex::test::waitUntil([&] { return (std::ifstream(pid_file) >> pid) && pid > 0; }, 10);
  return pid;
}

} // namespace

TEST_F(OutputPaths, InterruptKillsChildrenAndRemovesFiles)
{
  for (int sig : {SIGTERM, SIGINT}) {
    const std::string file = (dir_ / "partial.ply").string(), pid_file = (dir_ / "pid").string();
    fs::remove(pid_file);
    const pid_t tool = startTool(file, pid_file);
    const pid_t worker = readPid(pid_file);
    ASSERT_GT(worker, 0);
    ASSERT_TRUE(pcl_simplex::test::processAlive(worker));
    kill(tool, sig);
    int status = 0;
    ASSERT_EQ(waitpid(tool, &status, 0), tool);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status; // dies from the signal
    EXPECT_FALSE(fs::exists(file));
    EXPECT_TRUE(pcl_simplex::test::waitUntil([&] { return !pcl_simplex::test::processAlive(worker); }, 5)) << "worker " << worker << " survived";
  }
}

TEST_F(OutputPaths, ChildDiesWithItsParentEvenFromSigkill)
{
  const std::string file = (dir_ / "partial.ply").string(), pid_file = (dir_ / "pid").string();
  const pid_t tool = startTool(file, pid_file);
  const pid_t worker = readPid(pid_file);
  ASSERT_GT(worker, 0);
  kill(tool, SIGKILL);
  int status = 0;
  ASSERT_EQ(waitpid(tool, &status, 0), tool);
  EXPECT_TRUE(pcl_simplex::test::waitUntil([&] { return !pcl_simplex::test::processAlive(worker); }, 5)) << "worker " << worker << " survived";
}
