/**
 * @file search_result_codec.h
 * @brief SearchResult to bytes and back, bit for bit (doubles are copied, not printed).
 *
 * Internal to the core: worker processes hand their cluster results back this way
 * (ConfigurationSearch, `threads`). The fields are those of search_result_fields.h, the one
 * list that SearchResultSerialiser (JSON) uses too, so a field is added there only.
 */
#pragma once

#include <string>

#include "physics_mapper/core/result/search_result.h"

namespace physics_mapper
{
namespace core
{
class SearchResultCodec
{
 public:
  static std::string encode(const SearchResult& result);
  /** @return false if `bytes` is not a whole encoded result */
  static bool decode(const std::string& bytes, SearchResult* result);
};

}  // namespace core
}  // namespace physics_mapper
