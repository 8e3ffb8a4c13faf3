/**
 * @file core_library_test.cpp
 * @brief The core library as a whole: it links no ROS library (README, Architecture). Also the
 * gtest entry point of physics_mapper_core_test (catkin_add_gtest does not link gtest_main).
 */
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

namespace
{
/** @brief Output of `ldd` on the core shared library, one entry per line. */
std::vector<std::string> lddLines()
{
  std::vector<std::string> lines;
  const std::string command = std::string("ldd '") + PHYSICS_MAPPER_CORE_LIBRARY + "' 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe)
  {
    return lines;
  }
  char buffer[4096];
  while (fgets(buffer, sizeof(buffer), pipe))
  {
    lines.emplace_back(buffer);
  }
  pclose(pipe);
  return lines;
}

TEST(CoreLibraryTest, LinksNoRosLibrary)
{
  const std::vector<std::string> lines = lddLines();
  ASSERT_FALSE(lines.empty()) << "ldd printed nothing for " << PHYSICS_MAPPER_CORE_LIBRARY;
  bool links_ode = false;
  for (const std::string& line : lines)
  {
    EXPECT_EQ(line.find("not a dynamic executable"), std::string::npos) << line;
    for (const char* forbidden : { "libros", "libroscpp", "librosconsole", "libxmlrpcpp", "libtf2", "libcpp_common" })
    {
      EXPECT_EQ(line.find(forbidden), std::string::npos) << "the core links " << line;
    }
    links_ode = links_ode || line.find("libode") != std::string::npos;
  }
  EXPECT_TRUE(links_ode) << "ldd output does not look like the core's (no libode)";
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
