/**
 * @file ply_header_test.cpp
 * @brief PlyHeader: counts and the smallest sizes of their data, as assimp reads a header.
 */
#include "physics_mapper/core/mesh/internal/ply_header.h"

#include <gtest/gtest.h>

#include "physics_mapper/core/mesh/mesh_loader.h"

namespace physics_mapper
{
namespace mesh
{
namespace
{
const char* const kBinaryHeader =
    "ply\r\nformat binary_little_endian 1.0\r\ncomment element vertex 99999999999\r\nelement vertex 8\r\n"
    "property float x\r\nproperty float y\r\nproperty double z\r\nelement face 6\r\n"
    "property list uchar int vertex_indices\r\nproperty uint16 flags\r\nelement edge 2\r\nproperty int vertex1\r\n"
    "property color c\r\nproperty int vertex2\r\nend_header\r\n";
}  // namespace

TEST(PlyHeaderTest, ReadsCountsAndTheFewestBytesOfEachInstance)
{
  const std::string header = kBinaryHeader;
  const PlyHeader ply = PlyHeader::parse(header + std::string(100, '\0'));
  EXPECT_EQ(ply.headerBytes(), header.size());
  ASSERT_EQ(ply.elements().size(), 3u) << "a comment is no element";
  EXPECT_EQ(ply.elements()[0].count, 8u);
  EXPECT_EQ(ply.elements()[0].min_bytes, 16u);
  EXPECT_EQ(ply.elements()[1].min_bytes, 3u) << "an empty list (its uchar count) and a uint16";
  EXPECT_EQ(ply.elements()[2].min_bytes, 4u) << "properties after one of an unknown type are not read";
}

TEST(PlyHeaderTest, CountsMustFitTheDataAfterTheHeader)
{
  const std::string header = kBinaryHeader;
  // 8 x 16 + 6 x 3 + 2 x 4 = 154 bytes at least.
  EXPECT_NO_THROW(PlyHeader::parse(header).check(header.size() + 154, "exact.ply"));
  try
  {
    PlyHeader::parse(header).check(header.size() + 153, "short.ply");
    FAIL() << "a byte short must be refused";
  }
  catch (const MeshError& error)
  {
    EXPECT_EQ(error.field(), "resource");
    EXPECT_NE(std::string(error.what())
                  .find("'short.ply' claims 2 'edge' elements of at least 4 bytes each, after 146 bytes of "
                        "elements before, but has 153 bytes after its header"),
              std::string::npos)
        << error.what();
  }
  // ASCII: two bytes per value, the last without its separator; no end_header: no data at all.
  const std::string ascii = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n";
  EXPECT_NO_THROW(PlyHeader::parse(ascii).check(ascii.size() + 3, "a.ply"));
  EXPECT_THROW(PlyHeader::parse(ascii).check(ascii.size() + 2, "a.ply"), MeshError);
  const std::string unended = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n0\n";
  EXPECT_THROW(PlyHeader::parse(unended).check(unended.size(), "u.ply"), MeshError);
}

TEST(PlyHeaderTest, VerticesAndAllElementsAreBounded)
{
  const std::string many =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1000001\nproperty uchar x\nend_header\n";
  EXPECT_THROW(PlyHeader::parse(many).check(many.size() + 2000000, "v.ply"), MeshError);
  // Elements of no property take no bytes: only the total bounds them.
  const std::string empty = "ply\nformat ascii 1.0\nelement nothing 4000001\nend_header\n";
  EXPECT_THROW(PlyHeader::parse(empty).check(empty.size(), "e.ply"), MeshError);
  const std::string fine = "ply\nformat ascii 1.0\nelement nothing 4000000\nend_header\n";
  EXPECT_NO_THROW(PlyHeader::parse(fine).check(fine.size(), "f.ply"));
}

}  // namespace mesh
}  // namespace physics_mapper
