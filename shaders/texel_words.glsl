// Records read from a uniform texel buffer of 4-word texels (host/src/kernel.h, kTexelBinding):
// llvmpipe fetches a texel without branching, one 128-bit load per lane, where a storage buffer
// costs a branch per lane and per word. Records lie back to back, so one may start at any word
// of a texel: ReadWords fetches the texels that cover it and picks its words by that offset.
// Before including this file the includer defines CROWDIK_UNROLL (`[[unroll]]`) and
// CROWDIK_MAX_READ_WORDS, the longest record it reads. The host pads each texel buffer by a
// texel, so that the covering texels of the last record exist.

uint read_words[CROWDIK_MAX_READ_WORDS];

// Words [first, first + count) of `texels` into read_words[0 .. count), count a constant.
void ReadWords(usamplerBuffer texels, uint first, uint count) {
  uint base = first >> 2u, shift = first & 3u;
  uint w[CROWDIK_MAX_READ_WORDS + 8u];
  CROWDIK_UNROLL for (uint k = 0u; k < (count + 6u) / 4u; ++k) {
    uvec4 texel = texelFetch(texels, int(base + k));
    w[4u * k] = texel.x;
    w[4u * k + 1u] = texel.y;
    w[4u * k + 2u] = texel.z;
    w[4u * k + 3u] = texel.w;
  }
  CROWDIK_UNROLL for (uint i = 0u; i < count; ++i)
    read_words[i] = shift == 0u ? w[i] : shift == 1u ? w[i + 1u] : shift == 2u ? w[i + 2u] : w[i + 3u];
}
