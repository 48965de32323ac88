// Records read from a uniform texel buffer of 4-word texels (host/src/kernel.h, kTexelBinding):
// llvmpipe fetches a texel without branching, one 128-bit load per lane, where a storage buffer
// costs a branch per lane and per word. Records lie back to back, so one may start at any word
// of a texel: ReadTexels fetches the texels that cover it and ReadWord picks its words by that
// offset. Before including this file the includer defines CROWDIK_UNROLL (`[[unroll]]`) and
// CROWDIK_MAX_READ_WORDS, the longest record it reads. The host pads each texel buffer by a
// texel, so that the covering texels of the last record exist.
//
// The words are picked as they are used, never stored in arrays of words: lavapipe's copy
// propagation keeps an entry per stored array element and copies the list at every branch, so
// that arrays of words per record read (the texels' words, the record's, the caller's) would
// add to the copying at the humanoid kernel's creation (docs/ALGORITHM.md, "Input words picked,
// not stored").

uvec4 read_texels[(CROWDIK_MAX_READ_WORDS + 6u) / 4u];
uint read_shift;  // the record's first word in read_texels[0]

// The texels that cover words [first, first + count) of `texels`, count a constant.
void ReadTexels(usamplerBuffer texels, uint first, uint count) {
  uint base = first >> 2u;
  read_shift = first & 3u;
  CROWDIK_UNROLL for (uint k = 0u; k < (count + 6u) / 4u; ++k)
    read_texels[k] = texelFetch(texels, int(base + k));
}

// Word i of the record ReadTexels read, i a constant.
uint TexelWord(uint j) { return read_texels[j >> 2u][j & 3u]; }
uint ReadWord(uint i) {
  return read_shift == 0u   ? TexelWord(i)
         : read_shift == 1u ? TexelWord(i + 1u)
         : read_shift == 2u ? TexelWord(i + 2u)
                            : TexelWord(i + 3u);
}
float ReadFloat(uint i) { return uintBitsToFloat(ReadWord(i)); }
