// Removes redundant keyframes with glTF-Transform's `resample()`, the common tool for it, so
// arcbake's keys can be compared with what it leaves (`cargo bench --bench keys`).
//
//   node tools/resample.mjs IN OUT [tolerance]
//
// IN and OUT are .gltf or .glb (a .gltf is written with its buffers beside it). `tolerance` is
// resample()'s own: the largest difference, in each component separately, between a removed
// key's value and the line through its kept neighbours (default 1e-4, resample()'s default).
// Exit code 1 on any error (a message on stderr), 2 on a usage error.
import { NodeIO } from '@gltf-transform/core';
import { resample } from '@gltf-transform/functions';

const args = process.argv.slice(2);
if (args.length < 2 || args.length > 3) {
  console.error('usage: node tools/resample.mjs IN OUT [tolerance]');
  process.exit(2);
}
const [input, output, given] = args;
const tolerance = given === undefined ? 1e-4 : Number(given);
if (!(tolerance >= 0) || !Number.isFinite(tolerance)) {
  console.error(`resample: the tolerance must be a number ≥ 0, not ${given}`);
  process.exit(2);
}

try {
  const io = new NodeIO();
  const document = await io.read(input);
  await document.transform(resample({ tolerance }));
  await io.write(output, document);
} catch (e) {
  console.error(`resample: ${input}: ${e.message}`);
  process.exit(1);
}
