// The terrain of docs/ALGORITHM.md, "Terrain", the same operations as
// core/src/terrain.h, its twin: the grid cell under a point and the ground normal.
// The includer declares the texel buffer height_pair_texels (each sample with its neighbour in
// x) and `grid`, the terrain's TerrainGrid.

// docs/ALGORITHM.md, "Terrain": the grid cell under (x, z) and the position inside it.
float c_h00, c_h10, c_h01, c_h11, c_fx, c_fz;
bool TerrainCell(float x, float z) {
  vec3 origin = V3(grid.origin_ws);
  precise float gx = (x - origin.x) / grid.cell;
  precise float gz = (z - origin.z) / grid.cell;
  float max_x = float(grid.samples_x - 1u);
  float max_z = float(grid.samples_z - 1u);
  bool outside = gx < 0.0 || gz < 0.0 || gx > max_x || gz > max_z;
  gx = Min(Max(gx, 0.0), max_x);
  gz = Min(Max(gz, 0.0), max_z);
  uint ix = min(uint(floor(gx)), grid.samples_x - 2u);
  uint iz = min(uint(floor(gz)), grid.samples_z - 2u);
  precise float fx = gx - float(ix);
  precise float fz = gz - float(iz);
  c_fx = fx;
  c_fz = fz;
  uint row = iz * grid.samples_x + ix, far_row = row + grid.samples_x;
  vec4 near = uintBitsToFloat(texelFetch(height_pair_texels, int(row >> 1u)));
  vec4 far = uintBitsToFloat(texelFetch(height_pair_texels, int(far_row >> 1u)));
  vec2 near_pair = (row & 1u) == 0u ? near.xy : near.zw;
  vec2 far_pair = (far_row & 1u) == 0u ? far.xy : far.zw;
  c_h00 = near_pair.x;
  c_h10 = near_pair.y;
  c_h01 = far_pair.x;
  c_h11 = far_pair.y;
  return outside;
}

vec3 TerrainNormal(float x, float z) {
  TerrainCell(x, z);
  precise float dhdx = ((c_h10 - c_h00) * (1.0 - c_fz) + (c_h11 - c_h01) * c_fz) / grid.cell;
  precise float dhdz = ((c_h01 - c_h00) * (1.0 - c_fx) + (c_h11 - c_h10) * c_fx) / grid.cell;
  return SafeNormalize(vec3(-dhdx, 1.0, -dhdz), vec3(0.0, 1.0, 0.0));
}
