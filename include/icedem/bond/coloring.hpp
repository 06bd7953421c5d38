#pragma once
// Greedy colourings that let pair loads be scattered in parallel without shared writes: a
// colour's pairs (or chunks of consecutive bonds) share no particle.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "../core/error.hpp"
#include "../core/types.hpp"

namespace icedem {

/// Greedy edge colouring of pairs (u, v): every colour class touches each vertex at most once.
/// Deterministic (serial, in input order). Returns colour offsets and the pair order by colour.
/// Uses at most 2 max_degree - 1 colours; up to 256 colours are supported.
inline void color_pairs(index_t nvert, const std::vector<index_t>& u, const std::vector<index_t>& v,
                        std::vector<index_t>& offset, std::vector<index_t>& order,
                        std::vector<std::uint64_t>& mask_scratch,
                        std::vector<std::uint8_t>& color_scratch) {
  constexpr int words = 4;
  const std::size_t m = u.size();
  mask_scratch.assign(static_cast<std::size_t>(nvert) * words, 0);
  color_scratch.resize(m);
  int ncolor = 0;
  for (std::size_t e = 0; e < m; ++e) {
    const std::size_t pu = static_cast<std::size_t>(u[e]) * words,
                      pv = static_cast<std::size_t>(v[e]) * words;
    int c = -1;
    for (int w = 0; w < words && c < 0; ++w) {
      const std::uint64_t free = ~(mask_scratch[pu + static_cast<std::size_t>(w)] |
                                   mask_scratch[pv + static_cast<std::size_t>(w)]);
      if (free) c = w * 64 + __builtin_ctzll(free);
    }
    if (c < 0) throw SimulationError("edge colouring: a particle has more than 256 partners");
    mask_scratch[pu + static_cast<std::size_t>(c / 64)] |= std::uint64_t{1} << (c % 64);
    mask_scratch[pv + static_cast<std::size_t>(c / 64)] |= std::uint64_t{1} << (c % 64);
    color_scratch[e] = static_cast<std::uint8_t>(c);
    ncolor = std::max(ncolor, c + 1);
  }
  offset.assign(static_cast<std::size_t>(ncolor) + 1, 0);
  for (std::size_t e = 0; e < m; ++e) ++offset[static_cast<std::size_t>(color_scratch[e]) + 1];
  for (int c = 0; c < ncolor; ++c)
    offset[static_cast<std::size_t>(c) + 1] += offset[static_cast<std::size_t>(c)];
  order.resize(m);
  std::vector<index_t> fill(offset.begin(), offset.end() - 1);
  for (std::size_t e = 0; e < m; ++e)
    order[static_cast<std::size_t>(fill[color_scratch[e]]++)] = static_cast<index_t>(e);
}

/// Greedy colouring of bond chunks: the bonds (u[e], v[e]) are cut into chunks of `size`
/// consecutive bonds, and chunks that share a particle get different colours. Deterministic
/// (serial, in chunk order). Returns false, with nothing usable, if more than 256 colours would
/// be needed (a bond list in no spatial order); callers then try smaller chunks (size 1 is the
/// edge colouring of color_pairs, which never needs more than 2 max_degree - 1 colours).
inline bool color_chunks(index_t nvert, const std::vector<index_t>& u,
                         const std::vector<index_t>& v, index_t size, std::vector<index_t>& offset,
                         std::vector<index_t>& order, std::vector<std::uint64_t>& mask_scratch,
                         std::vector<std::uint8_t>& color_scratch) {
  constexpr int words = 4;
  const std::size_t m = u.size(), cs = static_cast<std::size_t>(size);
  const std::size_t nch = (m + cs - 1) / cs;
  mask_scratch.assign(static_cast<std::size_t>(nvert) * words, 0);
  color_scratch.resize(nch);
  int ncolor = 0;
  for (std::size_t ch = 0; ch < nch; ++ch) {
    const std::size_t e0 = ch * cs, e1 = std::min(m, e0 + cs);
    std::uint64_t used[words] = {0, 0, 0, 0};
    for (std::size_t e = e0; e < e1; ++e)
      for (const std::size_t p :
           {static_cast<std::size_t>(u[e]) * words, static_cast<std::size_t>(v[e]) * words})
        for (int w = 0; w < words; ++w) used[w] |= mask_scratch[p + static_cast<std::size_t>(w)];
    int c = -1;
    for (int w = 0; w < words && c < 0; ++w)
      if (~used[w]) c = w * 64 + __builtin_ctzll(~used[w]);
    if (c < 0) return false;
    const std::uint64_t bit = std::uint64_t{1} << (c % 64);
    for (std::size_t e = e0; e < e1; ++e) {
      mask_scratch[static_cast<std::size_t>(u[e]) * words + static_cast<std::size_t>(c / 64)] |=
          bit;
      mask_scratch[static_cast<std::size_t>(v[e]) * words + static_cast<std::size_t>(c / 64)] |=
          bit;
    }
    color_scratch[ch] = static_cast<std::uint8_t>(c);
    ncolor = std::max(ncolor, c + 1);
  }
  offset.assign(static_cast<std::size_t>(ncolor) + 1, 0);
  for (std::size_t ch = 0; ch < nch; ++ch)
    ++offset[static_cast<std::size_t>(color_scratch[ch]) + 1];
  for (int c = 0; c < ncolor; ++c)
    offset[static_cast<std::size_t>(c) + 1] += offset[static_cast<std::size_t>(c)];
  order.resize(nch);
  std::vector<index_t> fill(offset.begin(), offset.end() - 1);
  for (std::size_t ch = 0; ch < nch; ++ch)
    order[static_cast<std::size_t>(fill[color_scratch[ch]]++)] = static_cast<index_t>(ch);
  return true;
}

}  // namespace icedem
