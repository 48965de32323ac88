// Counts the pixels of the bodies' colours in a PNG screenshot of the viewer: the orange of
// crowdik's box bodies (crowd_glb.cpp, material "body") or the blue of the test characters' own
// (tools/characters/model.cpp, material "<name>_cloth"), and fails below a minimum: a page that
// drew nothing, or only the terrain, fails.
// Usage: node check_screenshot.mjs shot.png minimum-pixels
import { readFileSync } from 'node:fs';
import { PNG } from 'pngjs';

const [path, minimum] = process.argv.slice(2);
const png = PNG.sync.read(readFileSync(path));
let body = 0, lit = 0;
for (let i = 0; i < png.data.length; i += 4) {
  const [r, g, b] = [png.data[i], png.data[i + 1], png.data[i + 2]];
  const orange = r > 140 && r - b > 80 && g > 0.4 * r && g < 0.85 * r;
  const blue = b > 100 && b - r > 60 && g < 0.8 * b;
  if (orange || blue) ++body;
  if (r + g + b > 3 * 0x30) ++lit;
}
console.log(`${path}: ${png.width} x ${png.height}, ${body} pixels of the bodies' colours, ${lit} lit`);
process.exit(body >= Number(minimum) ? 0 : 1);
