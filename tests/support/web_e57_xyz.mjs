// Converts E57 files to XYZ text with the npm package web-e57 (an independent reader used as a
// test oracle), in one process so that the WebAssembly module is compiled once:
//   node --experimental-wasm-modules web_e57_xyz.mjs NPM_PREFIX OUT_DIR IN.e57...
// writes OUT_DIR/<i>.xyz for the i-th input, or OUT_DIR/<i>.err with web-e57's message.
import { promises as fs } from "fs";
import { pathToFileURL } from "url";
import path from "path";

const [prefix, outDir, ...inputs] = process.argv.slice(2);
const { convertE57 } = await import(
    pathToFileURL(path.join(prefix, "node_modules", "web-e57", "e57.js")).href);
for (const [i, input] of inputs.entries()) {
    try {
        const xyz = convertE57(new Uint8Array(await fs.readFile(input)), "XYZ");
        await fs.writeFile(path.join(outDir, `${i}.xyz`), xyz);
    } catch (e) {
        await fs.writeFile(path.join(outDir, `${i}.err`), String(e));
    }
}
