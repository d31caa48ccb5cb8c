// Decodes a LAZ file with the npm package laz-perf (an independent LASzip decoder, WASM) and
// writes every point as 20 bytes: int32 x, y, z, uint16 intensity, red, green, blue (0 without
// colour), little-endian. Used by io/laz_oracle_test.cpp, which compares them with floorscan's.
//   node decode.js LAZ_PERF_MODULE_DIR IN.laz OUT.bin
// laz-perf aborts the process on files it cannot decode; the caller treats a failed run as "no
// oracle for this file".
'use strict';
const fs = require('fs');

// Offset of red in a LAS point record of each format (LAS 1.4 R15 tables 7-17), 0 for none.
const RGB_OFFSET = [0, 0, 20, 28, 0, 28, 0, 30, 30, 0, 30];

async function main() {
    const [moduleDir, input, output] = process.argv.slice(2);
    const { create } = require(moduleDir);
    const lazPerf = await create();
    const file = fs.readFileSync(input);
    const filePtr = lazPerf._malloc(file.length);
    lazPerf.HEAPU8.set(file, filePtr);
    const laszip = new lazPerf.LASZip();
    laszip.open(filePtr, file.length);
    const count = laszip.getCount();
    const length = laszip.getPointLength();
    const rgb = RGB_OFFSET[laszip.getPointFormat() & 0x3f] || 0;
    const point = lazPerf._malloc(length);
    const out = Buffer.alloc(count * 20);
    for (let i = 0; i < count; ++i) {
        laszip.getPoint(point);
        const v = new DataView(lazPerf.HEAPU8.buffer, point, length);
        const o = i * 20;
        out.writeInt32LE(v.getInt32(0, true), o);
        out.writeInt32LE(v.getInt32(4, true), o + 4);
        out.writeInt32LE(v.getInt32(8, true), o + 8);
        out.writeUInt16LE(v.getUint16(12, true), o + 12);
        for (let c = 0; c < 3; ++c) {
            out.writeUInt16LE(rgb ? v.getUint16(rgb + 2 * c, true) : 0, o + 14 + 2 * c);
        }
    }
    laszip.delete();
    fs.writeFileSync(output, out);
}

main().catch((e) => {
    console.error(`laz-perf: ${e}`);
    process.exit(1);
});
