/**
 * @file ply_header.h
 * @brief The element counts of a PLY header, checked against the bytes that follow it.
 *
 * Internal to the mesh library (MeshFileCheck calls it).
 */
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace physics_mapper
{
namespace mesh
{
/**
 * @brief What a PLY header claims, read as assimp reads it: each `element <name> <count>`
 * with the properties that follow it (up to the first of a type assimp does not know, as
 * assimp stops there).
 *
 * assimp reserves and builds every element the header announces before reading the data, so the
 * counts are checked against the smallest size their instances can take in the data that
 * follows the header: the sizes of the scalar properties and of the lists' counts (a list may
 * be empty) in a binary file, two bytes per value ("0 ") in an ASCII one.
 */
class PlyHeader
{
 public:
  /** Elements of all kinds together: each costs assimp tens of bytes before any is checked. */
  static constexpr std::int64_t kMaxElements = 4000000;

  struct Element
  {
    std::string name;
    std::uint64_t count = 0;
    /** The fewest bytes one instance takes after the header (0: no property assimp reads). */
    std::uint64_t min_bytes = 0;
  };

  /** @brief Reads the header of `data` (up to its `end_header` line, or the whole of it). */
  static PlyHeader parse(const std::string& data);

  /**
   * @brief Throws MeshError("resource") if the elements, in the order of the header, cannot fit
   * in the data after it, if the `vertex` elements are more than
   * core::InputCheck::kMaxMeshVertices or all elements more than kMaxElements.
   */
  void check(std::size_t file_bytes, const std::string& name) const;

  const std::vector<Element>& elements() const
  {
    return elements_;
  }
  /** Bytes up to and including the `end_header` line (the whole file without one). */
  std::size_t headerBytes() const
  {
    return header_bytes_;
  }

 private:
  enum class Format
  {
    kUnknown,
    kAscii,
    kBinary
  };
  void readLine(const std::vector<std::string>& tokens, bool* properties_open);
  std::uint64_t valueBytes(const std::string& type) const;

  Format format_ = Format::kUnknown;
  std::size_t header_bytes_ = 0;
  std::vector<Element> elements_;
};

}  // namespace mesh
}  // namespace physics_mapper
