// Converts an E57 file to XYZ text with the npm package web-e57 (an independent reader used as
// a test oracle): node --experimental-wasm-modules web_e57_xyz.mjs NPM_PREFIX IN.e57 OUT.xyz
// Exit 0 on success, 3 when web-e57 cannot read the file (its message on stderr).
import { promises as fs } from "fs";
import { pathToFileURL } from "url";
import path from "path";

const [prefix, input, output] = process.argv.slice(2);
const { convertE57 } = await import(
    pathToFileURL(path.join(prefix, "node_modules", "web-e57", "e57.js")).href);
try {
    const xyz = convertE57(new Uint8Array(await fs.readFile(input)), "XYZ");
    await fs.writeFile(output, xyz);
} catch (e) {
    console.error(`web-e57: ${String(e)}`);
    process.exit(3);
}
