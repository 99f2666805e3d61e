#!/usr/bin/env node
// The Khronos glTF validator (npm `gltf-validator`) on each file named: a summary of its
// report (errors, warnings, infos, hints, the first messages); exit 1 when any file has an
// error, 2 when a file cannot be read or is not glTF at all.
//   node validate.mjs [--json] [--max N] FILE...
// --json prints one JSON object ({"files": [...]}) instead of the lines, for a test to read.
import { readFile } from "node:fs/promises";
import path from "node:path";
import validator from "gltf-validator";

const args = process.argv.slice(2);
let json = false;
let shown = 8;
const files = [];
for (let i = 0; i < args.length; i++) {
    if (args[i] === "--json") json = true;
    else if (args[i] === "--max") shown = Number(args[++i]);
    else files.push(args[i]);
}
if (files.length === 0) {
    console.error("usage: node validate.mjs [--json] [--max N] FILE.glb|FILE.gltf...");
    process.exit(2);
}

const severities = ["error", "warning", "info", "hint"];
const out = [];
let status = 0;
for (const file of files) {
    let report;
    try {
        const bytes = new Uint8Array(await readFile(file));
        report = await validator.validateBytes(bytes, {
            uri: path.basename(file),
            maxIssues: 0, // all of them: the counts are the point
            externalResourceFunction: (uri) => readFile(path.resolve(path.dirname(file), decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
        });
    } catch (e) {
        console.error(`${file}: the validator could not read it: ${e}`);
        process.exit(2);
    }
    const issues = report.issues;
    const messages = issues.messages.map((m) => ({ code: m.code, severity: severities[m.severity] ?? String(m.severity), pointer: m.pointer ?? "", message: m.message }));
    // One line a code, with how often it occurs: thousands of trees repeat one message.
    const byCode = {};
    for (const m of messages) {
        const k = `${m.severity} ${m.code}`;
        if (!byCode[k]) byCode[k] = { severity: m.severity, code: m.code, count: 0, first: m };
        byCode[k].count++;
    }
    const summary = {
        file,
        validator: `${report.validatorVersion}`,
        mimeType: report.mimeType,
        numErrors: issues.numErrors,
        numWarnings: issues.numWarnings,
        numInfos: issues.numInfos,
        numHints: issues.numHints,
        truncated: issues.truncated,
        codes: Object.values(byCode).map((c) => ({ severity: c.severity, code: c.code, count: c.count, pointer: c.first.pointer, message: c.first.message })),
        info: report.info ?? {},
    };
    out.push(summary);
    if (issues.numErrors > 0) status = 1;
    if (!json) {
        const info = summary.info;
        console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ${issues.numInfos} infos, ${issues.numHints} hints` +
            ` (glTF Validator ${summary.validator}; ${info.generator ?? "no generator"}; extensions used: ${(info.extensionsUsed ?? []).join(", ") || "none"};` +
            ` ${info.drawCallCount ?? "?"} draw calls, ${info.totalVertexCount ?? "?"} vertices, ${info.totalTriangleCount ?? "?"} triangles)`);
        for (const c of summary.codes.slice(0, shown)) {
            console.log(`  ${c.severity} ${c.code} ×${c.count}: ${c.message}${c.pointer ? ` (${c.pointer})` : ""}`);
        }
        if (summary.codes.length > shown) console.log(`  ... ${summary.codes.length - shown} more codes`);
    }
}
if (json) console.log(JSON.stringify({ files: out }));
process.exit(status);
