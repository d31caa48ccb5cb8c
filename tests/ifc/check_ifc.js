// Checks plan.ifc against plan.json with an independent reader, web-ifc (its STEP parser and
// its geometry kernel), because web-ifc also loads broken files without complaint:
//   node check_ifc.js plan.ifc plan.json
// Exit 0 when every check holds; otherwise each failure on its own line and exit 1.
'use strict';
const fs = require('fs');
const WebIFC = require('web-ifc');

const MM = 0.001;
const DEFAULT_THICKNESS = 0.10;  // IfcOptions::default_wall_thickness_m
const failures = [];
let checks = 0;
function check(ok, what) {
    ++checks;
    if (!ok) failures.push(what);
    return ok;
}
function near(a, b, tol, what) {
    return check(Number.isFinite(a) && Math.abs(a - b) <= tol, `${what}: ${a} vs ${b} (tolerance ${tol})`);
}

const drawable = (p) => Number.isFinite(p[0]) && Number.isFinite(p[1]) && Math.abs(p[0]) <= 1e7 && Math.abs(p[1]) <= 1e7;
const sub = (a, b) => a.map((v, k) => v - b[k]);
const dot = (a, b) => a.reduce((s, v, k) => s + v * b[k], 0);
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];

// The triangles of a product in the plan frame: web-ifc hands out y-up geometry for WebGL, so
// (x, y, z) goes back to (x, -z, y).
function triangles(api, model, id) {
    const out = [];
    const mesh = api.GetFlatMesh(model, id);
    for (let i = 0; i < mesh.geometries.size(); ++i) {
        const placed = mesh.geometries.get(i);
        const T = placed.flatTransformation;
        const g = api.GetGeometry(model, placed.geometryExpressID);
        const v = api.GetVertexArray(g.GetVertexData(), g.GetVertexDataSize());
        const index = api.GetIndexArray(g.GetIndexData(), g.GetIndexDataSize());
        const at = (k) => {
            const x = v[6 * k], y = v[6 * k + 1], z = v[6 * k + 2];
            const X = T[0] * x + T[4] * y + T[8] * z + T[12];
            const Y = T[1] * x + T[5] * y + T[9] * z + T[13];
            const Z = T[2] * x + T[6] * y + T[10] * z + T[14];
            return [X, -Z, Y];
        };
        for (let t = 0; t + 2 < index.length; t += 3) out.push([at(index[t]), at(index[t + 1]), at(index[t + 2])]);
        g.delete();
    }
    return out;
}

function volume(tris) {  // divergence theorem over a closed mesh
    return tris.reduce((s, [a, b, c]) => s + dot(a, cross(b, c)) / 6, 0);
}

// Moeller-Trumbore: does the segment p + t d, t in [0, 1], cross the triangle?
function hits(p, d, [a, b, c]) {
    const e1 = sub(b, a), e2 = sub(c, a), h = cross(d, e2), det = dot(e1, h);
    if (Math.abs(det) < 1e-12) return false;
    const s = sub(p, a), u = dot(s, h) / det;
    if (u < 0 || u > 1) return false;
    const q = cross(s, e1), w = dot(d, q) / det;
    if (w < 0 || u + w > 1) return false;
    const t = dot(e2, q) / det;
    return t >= 0 && t <= 1;
}

function value(x) {
    return x && typeof x === 'object' && 'value' in x ? x.value : x;
}
function ids(api, model, type) {
    const v = api.GetLineIDsWithType(model, type);
    const out = [];
    for (let i = 0; i < v.size(); ++i) out.push(v.get(i));
    return out;
}
function lines(api, model, type) {
    return ids(api, model, type).map((id) => api.GetLine(model, id));
}

// Base quantities by element id: {name: value}.
function quantitiesByElement(api, model) {
    const out = new Map();
    for (const rel of lines(api, model, WebIFC.IFCRELDEFINESBYPROPERTIES)) {
        const set = api.GetLine(model, value(rel.RelatingPropertyDefinition));
        if (set.type !== WebIFC.IFCELEMENTQUANTITY) continue;
        const q = {};
        for (const ref of set.Quantities) {
            const quantity = api.GetLine(model, value(ref));
            q[value(quantity.Name)] = value(quantity.LengthValue ?? quantity.AreaValue ?? quantity.VolumeValue);
        }
        for (const el of rel.RelatedObjects) out.set(value(el), {set: value(set.Name), ...q});
    }
    return out;
}

function checkHeader(text, api, model) {
    check(/FILE_SCHEMA\(\('IFC4'\)\)/.test(text), 'FILE_SCHEMA is IFC4');
    check(!/\d{4}-\d\d-\d\dT/.test(text) || /1970-01-01T00:00:00/.test(text), 'no wall-clock time stamp');
    check(ids(api, model, WebIFC.IFCPROJECT).length === 1, 'one IfcProject');
    check(ids(api, model, WebIFC.IFCSITE).length === 1, 'one IfcSite');
    check(ids(api, model, WebIFC.IFCBUILDING).length === 1, 'one IfcBuilding');
    const units = lines(api, model, WebIFC.IFCSIUNIT);
    check(units.some((u) => value(u.UnitType) === 'LENGTHUNIT' && value(u.Name) === 'METRE' && !u.Prefix), 'length unit: metre');
    // Every GlobalId: 22 characters of IFC's alphabet, all distinct.
    const guids = [...text.matchAll(/^#\d+=IFC\w+\('([^']*)',#/gm)].map((m) => m[1]);
    check(guids.length > 10, 'GlobalIds found');
    check(guids.every((g) => /^[0-3][0-9A-Za-z_$]{21}$/.test(g)), 'GlobalIds are 22 IFC base-64 characters');
    check(new Set(guids).size === guids.length, 'GlobalIds are unique');
    // Every #reference points at an instance in the file.
    const defined = new Set([...text.matchAll(/^#(\d+)=/gm)].map((m) => m[1]));
    const used = [...text.matchAll(/#(\d+)(?!\d*=)/g)].map((m) => m[1]);
    check(used.every((r) => defined.has(r)), 'every reference resolves');
}

// Storeys by elevation, matched to the plan's levels in order.
function checkStoreys(api, model, plan) {
    const storeys = lines(api, model, WebIFC.IFCBUILDINGSTOREY);
    check(storeys.length === plan.levels.length, `storeys ${storeys.length} vs levels ${plan.levels.length}`);
    const contained = new Map(), aggregated = new Map();
    for (const rel of lines(api, model, WebIFC.IFCRELCONTAINEDINSPATIALSTRUCTURE)) {
        for (const el of rel.RelatedElements) contained.set(value(el), value(rel.RelatingStructure));
    }
    for (const rel of lines(api, model, WebIFC.IFCRELAGGREGATES)) {
        for (const el of rel.RelatedObjects) aggregated.set(value(el), value(rel.RelatingObject));
    }
    plan.levels.forEach((level, i) => {
        const s = storeys[i];
        if (!s) return;
        near(value(s.Elevation), level.floor_z, MM, `storey ${i} elevation`);
    });
    return {storeys, contained, aggregated};
}

function checkWalls(api, model, plan, spatial, quantities) {
    const walls = lines(api, model, WebIFC.IFCWALL);
    const byStorey = new Map();
    for (const w of walls) {
        const storey = spatial.contained.get(w.expressID);
        check(storey !== undefined, `wall ${value(w.Tag)} is contained in a storey`);
        if (!byStorey.has(storey)) byStorey.set(storey, new Map());
        byStorey.get(storey).set(value(w.Tag), w);
    }
    let count = 0;
    plan.levels.forEach((level, li) => {
        const storey = spatial.storeys[li];
        const mine = byStorey.get(storey && storey.expressID) || new Map();
        const expected = level.walls.filter((w) => drawable(w.start) && drawable(w.end) && Math.hypot(w.end[0] - w.start[0], w.end[1] - w.start[1]) > 1e-6);
        check(mine.size === expected.length, `level ${li}: walls ${mine.size} vs ${expected.length}`);
        for (const pw of expected) {
            const w = mine.get(pw.id);
            if (!check(w !== undefined, `level ${li}: wall ${pw.id} in the IFC`)) continue;
            ++count;
            const length = Math.hypot(pw.end[0] - pw.start[0], pw.end[1] - pw.start[1]);
            const q = quantities.get(w.expressID) || {};
            check(q.set === 'Qto_WallBaseQuantities', `wall ${pw.id}: Qto_WallBaseQuantities`);
            near(q.Length, length, MM, `wall ${pw.id} length`);
            if (pw.thickness_m) near(q.Width, pw.thickness_m, MM, `wall ${pw.id} width`);
            // The axis representation is the centre line.
            const shape = api.GetLine(model, value(w.Representation), true);
            const axis = shape.Representations.find((r) => value(r.RepresentationIdentifier) === 'Axis');
            if (check(axis !== undefined, `wall ${pw.id}: Axis representation`)) {
                const pts = axis.Items[0].Points.map((p) => p.Coordinates.map(value));
                near(Math.hypot(pts[1][0] - pts[0][0], pts[1][1] - pts[0][1]), length, MM, `wall ${pw.id} axis length`);
            }
            const body = shape.Representations.find((r) => value(r.RepresentationIdentifier) === 'Body');
            check(body !== undefined && value(body.RepresentationType) === 'SweptSolid', `wall ${pw.id}: SweptSolid body`);
            // The body's mesh covers the centre line, reaching on at most a wall thickness at
            // junctions, as thick and as high as the wall.
            const frame = wallFrame(pw);
            const b = bounds(triangles(api, model, w.expressID).flat().map((p) => local(frame, p, level.floor_z)));
            near(b.lo[0], -endReach(level, pw, pw.start, frame), MM, `wall ${pw.id} body at its start`);
            near(b.hi[0], length + endReach(level, pw, pw.end, frame), MM, `wall ${pw.id} body at its end`);
            if (pw.thickness_m) near(b.hi[1] - b.lo[1], pw.thickness_m, MM, `wall ${pw.id} body thickness`);
            near(b.lo[1] + b.hi[1], 0, MM, `wall ${pw.id} body centred on its axis`);
            near(b.hi[2], q.Height, MM, `wall ${pw.id} body height`);
            near(b.lo[2], 0, MM, `wall ${pw.id} body stands on the storey floor`);
        }
    });
    return {walls, count};
}

// How far a wall's body reaches past its end point, as the plan views draw it (docs/outputs.md):
// half the thickness of a crossing wall it touches, nothing where a wall continues straight on.
function endReach(level, pw, end, frame) {
    const thick = (w) => (w.thickness_m > 0 ? w.thickness_m : DEFAULT_THICKNESS);
    const others = level.walls.filter((w) => w !== pw && drawable(w.start) && drawable(w.end));
    const straight = (w) => {
        const f = wallFrame(w);
        return Math.abs(frame.u[0] * f.u[1] - frame.u[1] * f.u[0]) <= 0.26;
    };
    const near3 = (p) => Math.hypot(p[0] - end[0], p[1] - end[1]) <= 0.03;
    if (others.some((w) => straight(w) && (near3(w.start) || near3(w.end)))) return 0;
    let reach = 0;
    for (const w of others) {
        if (straight(w)) continue;
        if (segmentDistance(end, w.start, w.end) <= thick(w) / 2 + 0.03) reach = Math.max(reach, thick(w) / 2);
    }
    return reach;
}
function segmentDistance(p, a, b) {
    const ab = [b[0] - a[0], b[1] - a[1]], ap = [p[0] - a[0], p[1] - a[1]];
    const t = Math.max(0, Math.min(1, (ap[0] * ab[0] + ap[1] * ab[1]) / (ab[0] * ab[0] + ab[1] * ab[1])));
    return Math.hypot(ap[0] - t * ab[0], ap[1] - t * ab[1]);
}

// The wall's frame in the plan: start, direction u, normal n.
function wallFrame(pw) {
    const len = Math.hypot(pw.end[0] - pw.start[0], pw.end[1] - pw.start[1]);
    const u = [(pw.end[0] - pw.start[0]) / len, (pw.end[1] - pw.start[1]) / len, 0];
    return {o: [pw.start[0], pw.start[1]], u, n: [-u[1], u[0], 0], len};
}
function local(frame, p, floor) {
    const d = [p[0] - frame.o[0], p[1] - frame.o[1], 0];
    return [dot(d, frame.u), dot(d, frame.n), p[2] - floor];
}
function bounds(points) {
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (const p of points) for (let k = 0; k < 3; ++k) lo[k] = Math.min(lo[k], p[k]), hi[k] = Math.max(hi[k], p[k]);
    return {lo, hi};
}

// Openings void their walls (the relation exists, the opening lies within the wall, the wall's
// mesh has a hole there and lost the opening's volume), doors and windows fill them.
function checkOpenings(api, model, plan, walls, spatial) {
    const wallById = new Map(walls.walls.map((w) => [w.expressID, w]));
    const voids = new Map(lines(api, model, WebIFC.IFCRELVOIDSELEMENT).map((r) => [value(r.RelatedOpeningElement), value(r.RelatingBuildingElement)]));
    const fills = new Map(lines(api, model, WebIFC.IFCRELFILLSELEMENT).map((r) => [value(r.RelatedBuildingElement), value(r.RelatingOpeningElement)]));
    // Ids are unique per level: openings go by their wall's storey, doors and windows by theirs.
    const openings = lines(api, model, WebIFC.IFCOPENINGELEMENT);
    const byName = new Map(openings.map((o) => [`${spatial.contained.get(voids.get(o.expressID))}/${value(o.Name)}`, o]));
    const fillers = [...lines(api, model, WebIFC.IFCDOOR), ...lines(api, model, WebIFC.IFCWINDOW)];
    const fillerByTag = new Map(fillers.map((f) => [`${spatial.contained.get(f.expressID)}/${value(f.Tag)}`, f]));
    const openingVolume = new Map();  // wall id -> volume the openings take out
    let expectedDoors = 0, expectedWindows = 0, expectedOpenings = 0;
    plan.levels.forEach((level, li) => {
        const floor = level.floor_z;
        const storey = spatial.storeys[li] && spatial.storeys[li].expressID;
        for (const po of level.openings) {
            const pw = level.walls.find((w) => w.id === po.wall);
            if (!pw || !drawable(po.center) || !(po.width_m > 0)) continue;
            ++expectedOpenings;
            if (po.type === 'door') ++expectedDoors;
            if (po.type === 'window') ++expectedWindows;
            const o = byName.get(`${storey}/${po.id}`);
            if (!check(o !== undefined, `opening ${po.id} in the IFC`)) continue;
            const wallId = voids.get(o.expressID);
            const wall = wallById.get(wallId);
            if (!check(wall !== undefined && value(wall.Tag) === po.wall, `opening ${po.id} voids wall ${po.wall}`)) continue;
            check(spatial.contained.get(wallId) === spatial.storeys[li].expressID, `opening ${po.id}: its wall is on level ${li}`);
            const frame = wallFrame(pw);
            const ob = bounds(triangles(api, model, o.expressID).flat().map((p) => local(frame, p, floor)));
            const wb = bounds(triangles(api, model, wallId).flat().map((p) => local(frame, p, floor)));
            const along = ob.hi[0] - ob.lo[0], height = ob.hi[2] - ob.lo[2];
            check(ob.lo[0] >= wb.lo[0] - MM && ob.hi[0] <= wb.hi[0] + MM, `opening ${po.id} lies within its wall's length`);
            check(ob.lo[2] >= -MM && ob.hi[2] <= wb.hi[2] + MM, `opening ${po.id} lies within its wall's height`);
            check(ob.lo[1] <= wb.lo[1] && ob.hi[1] >= wb.hi[1], `opening ${po.id} goes through its wall`);
            near(along, po.width_m, MM, `opening ${po.id} width`);
            near(height, Math.min(po.top_m, wb.hi[2]) - po.bottom_m, MM, `opening ${po.id} height`);
            const thickness = wb.hi[1] - wb.lo[1];
            openingVolume.set(wallId, (openingVolume.get(wallId) || 0) + along * height * thickness);
            // A segment across the wall through the opening's centre meets no wall face.
            const mid = [(ob.lo[0] + ob.hi[0]) / 2, 0, (ob.lo[2] + ob.hi[2]) / 2];
            const p = [frame.o[0] + mid[0] * frame.u[0] - 1 * frame.n[0], frame.o[1] + mid[0] * frame.u[1] - 1 * frame.n[1], floor + mid[2]];
            const d = [2 * frame.n[0], 2 * frame.n[1], 0];
            const crossings = triangles(api, model, wallId).filter((t) => hits(p, d, t)).length;
            check(crossings === 0, `wall ${po.wall} has a hole at opening ${po.id} (${crossings} faces across it)`);
            if (po.type === 'opening') continue;
            const f = fillerByTag.get(`${storey}/${po.id}`);
            if (!check(f !== undefined, `${po.type} ${po.id} in the IFC`)) continue;
            check(f.type === (po.type === 'door' ? WebIFC.IFCDOOR : WebIFC.IFCWINDOW), `${po.id} is an Ifc${po.type}`);
            check(fills.get(f.expressID) === o.expressID, `${po.id} fills its opening`);
            near(value(f.OverallWidth), po.width_m, MM, `${po.id} overall width`);
            near(value(f.OverallHeight), height, MM, `${po.id} overall height`);
            check(spatial.contained.get(f.expressID) !== undefined, `${po.id} is contained in a storey`);
        }
    });
    check(openings.length === expectedOpenings, `openings ${openings.length} vs ${expectedOpenings}`);
    check(lines(api, model, WebIFC.IFCDOOR).length === expectedDoors, `doors vs ${expectedDoors}`);
    check(lines(api, model, WebIFC.IFCWINDOW).length === expectedWindows, `windows vs ${expectedWindows}`);
    return openingVolume;
}

// The wall's mesh is its swept rectangle less the openings' part of it (web-ifc's boolean).
function checkWallVolumes(api, model, walls, openingVolume) {
    for (const w of walls.walls) {
        const shape = api.GetLine(model, value(w.Representation), true);
        const body = shape.Representations.find((r) => value(r.RepresentationIdentifier) === 'Body');
        const solid = body.Items[0];
        const swept = value(solid.SweptArea.XDim) * value(solid.SweptArea.YDim) * value(solid.Depth);
        const expected = swept - (openingVolume.get(w.expressID) || 0);
        const got = volume(triangles(api, model, w.expressID));
        near(got, expected, 0.005 * swept, `wall ${value(w.Tag)} mesh volume (openings cut out)`);
    }
}

function polygonArea(points) {
    let a = 0;
    for (let i = 0; i < points.length; ++i) {
        const p = points[i], q = points[(i + 1) % points.length];
        a += p[0] * q[1] - q[0] * p[1];
    }
    return a / 2;
}

function checkSpaces(api, model, plan, spatial, quantities) {
    const spaces = lines(api, model, WebIFC.IFCSPACE);
    const expected = plan.levels.reduce((n, l) => n + l.rooms.length, 0);
    check(spaces.length === expected, `spaces ${spaces.length} vs rooms ${expected}`);
    const byStorey = new Map();
    for (const s of spaces) {
        const storey = spatial.aggregated.get(s.expressID);
        check(storey !== undefined, `space ${value(s.Name)} is part of a storey`);
        if (!byStorey.has(storey)) byStorey.set(storey, []);
        byStorey.get(storey).push(s);
    }
    plan.levels.forEach((level, li) => {
        const mine = byStorey.get(spatial.storeys[li] && spatial.storeys[li].expressID) || [];
        check(mine.length === level.rooms.length, `level ${li}: spaces ${mine.length} vs rooms ${level.rooms.length}`);
        level.rooms.forEach((room, r) => {
            const s = mine[r];
            if (!s) return;
            check(value(s.Name) === room.name, `space ${r} named ${value(s.Name)} vs ${room.name}`);
            const tolerance = 1e-4;  // m², 1 cm² (float32 mesh vertices)
            const q = quantities.get(s.expressID) || {};
            check(q.set === 'Qto_SpaceBaseQuantities', `${room.name}: Qto_SpaceBaseQuantities`);
            near(q.NetFloorArea, room.area_m2, tolerance, `${room.name} net floor area`);
            near(q.NetPerimeter, room.perimeter_m, MM, `${room.name} perimeter`);
            near(q.Height, room.ceiling_height_m, MM, `${room.name} height`);
            // Geometry: the floor faces of its mesh cover the room's area, up to its ceiling.
            const tris = triangles(api, model, s.expressID);
            let floorArea = 0;
            for (const [a, b, c] of tris) {
                const n = cross(sub(b, a), sub(c, a));
                if (n[2] < 0 && Math.abs(a[2] - level.floor_z) < MM) floorArea += -n[2] / 2;
            }
            near(floorArea, room.area_m2, tolerance, `${room.name} mesh floor area`);
            const b = bounds(tris.flat());
            near(b.hi[2] - b.lo[2], room.ceiling_height_m, MM, `${room.name} mesh height`);
            near(volume(tris), room.area_m2 * room.ceiling_height_m, tolerance * room.ceiling_height_m, `${room.name} mesh volume`);
            near(polygonArea(room.polygon), room.area_m2, tolerance, `${room.name} plan.json polygon area`);
            // Every corner of the room is a corner of the space's floor.
            const floorPoints = tris.flat().filter((p) => Math.abs(p[2] - level.floor_z) < MM);
            for (const c of room.polygon) {
                const d = Math.min(...floorPoints.map((p) => Math.hypot(p[0] - c[0], p[1] - c[1])));
                near(d, 0, MM, `${room.name}: corner (${c}) on the space's floor`);
            }
        });
    });
}

(async () => {
    const [ifcPath, planPath] = process.argv.slice(2);
    const text = fs.readFileSync(ifcPath, 'utf8');
    const plan = JSON.parse(fs.readFileSync(planPath, 'utf8'));
    const api = new WebIFC.IfcAPI();
    await api.Init();
    const model = api.OpenModel(new Uint8Array(fs.readFileSync(ifcPath)), {COORDINATE_TO_ORIGIN: false});
    check(api.GetModelSchema(model) === 'IFC4', `schema ${api.GetModelSchema(model)}`);
    checkHeader(text, api, model);
    const spatial = checkStoreys(api, model, plan);
    const quantities = quantitiesByElement(api, model);
    const walls = checkWalls(api, model, plan, spatial, quantities);
    const openingVolume = checkOpenings(api, model, plan, walls, spatial);
    checkWallVolumes(api, model, walls, openingVolume);
    checkSpaces(api, model, plan, spatial, quantities);
    api.CloseModel(model);
    const summary = `${ifcPath}: ${checks} checks, ${walls.count} walls, ` +
        `${plan.levels.reduce((n, l) => n + l.rooms.length, 0)} spaces, ${plan.levels.length} storeys`;
    if (failures.length) {
        for (const f of failures) console.error(`FAIL ${f}`);
        console.error(`${summary}: ${failures.length} failed`);
        process.exit(1);
    }
    console.log(`${summary}: all passed`);
})().catch((e) => {
    console.error(`FAIL ${e.stack || e}`);
    process.exit(1);
});
