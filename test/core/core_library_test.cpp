/**
 * @file core_library_test.cpp
 * @brief The core as a whole: no core library links a ROS library, and each third-party library
 * is linked by the one core library that wraps it (README, docs/architecture.md).
 */
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace
{
/** @brief The core libraries' files, from PHYSICS_MAPPER_CORE_LIBRARIES (':'-separated). */
std::vector<std::string> coreLibraries()
{
  std::vector<std::string> files;
  std::stringstream list(PHYSICS_MAPPER_CORE_LIBRARIES);
  std::string file;
  while (std::getline(list, file, ':'))
    files.push_back(file);
  return files;
}

/** @brief Output of `readelf -d` (the library's own NEEDED entries, not its dependencies'). */
std::string neededLibraries(const std::string& library)
{
  std::string output;
  FILE* pipe = popen(("readelf -d '" + library + "' 2>&1").c_str(), "r");
  if (!pipe)
    return output;
  char buffer[4096];
  while (fgets(buffer, sizeof(buffer), pipe))
    output += buffer;
  pclose(pipe);
  return output;
}

/** @brief The concern of a core library file: libphysics_mapper_<concern>.so. */
std::string concernOf(const std::string& file)
{
  const std::string prefix = "libphysics_mapper_";
  const std::size_t start = file.rfind(prefix) + prefix.size();
  return file.substr(start, file.rfind(".so") - start);
}

TEST(CoreLibraryTest, LinksNoRosLibraryAndWrapsEachThirdPartyLibraryOnce)
{
  const std::vector<std::string> libraries = coreLibraries();
  ASSERT_GE(libraries.size(), 8u);
  const std::map<std::string, std::string> wrapper = {
      {"libode", "physics"}, {"libembree", "depth"}, {"libqhull", "geometry"}, {"libassimp", "mesh"}};
  std::map<std::string, int> linked;
  for (const std::string& library : libraries)
  {
    const std::string needed = neededLibraries(library);
    ASSERT_NE(needed.find("NEEDED"), std::string::npos) << library << ": " << needed;
    for (const char* forbidden : {"libros", "libroscpp", "librosconsole", "libxmlrpcpp", "libtf2", "libcpp_common"})
      EXPECT_EQ(needed.find(forbidden), std::string::npos) << library << " links " << forbidden;
    for (const auto& entry : wrapper)
      if (needed.find(entry.first) != std::string::npos)
      {
        ++linked[entry.first];
        EXPECT_EQ(concernOf(library), entry.second) << library << " links " << entry.first;
      }
  }
  for (const auto& entry : wrapper)
    EXPECT_EQ(linked[entry.first], 1) << entry.first << " is linked by " << linked[entry.first] << " core libraries";
}

}  // namespace
