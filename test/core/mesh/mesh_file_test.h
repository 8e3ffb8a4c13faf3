/**
 * @file mesh_file_test.h
 * @brief The mesh tests' fixture: a fresh temporary directory per test, removed after it, into
 * which write() puts the model files a test loads.
 */
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace physics_mapper
{
namespace mesh
{
class MeshFileTest : public ::testing::Test
{
 protected:
  void SetUp() override
  {
    char pattern[] = "/tmp/physics_mapper_mesh_test.XXXXXX";
    dir_ = mkdtemp(pattern);
  }
  void TearDown() override
  {
    std::system(("rm -rf '" + dir_ + "'").c_str());
  }
  /** @brief Writes `content` (bytes) to `name` in the directory; its path. */
  std::string write(const std::string& name, const std::string& content)
  {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }

  std::string dir_;
};

}  // namespace mesh
}  // namespace physics_mapper
