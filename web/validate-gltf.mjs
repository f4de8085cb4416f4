#!/usr/bin/env node
// Validates glTF files with the Khronos glTF validator (npm gltf-validator, web/package-lock.json):
//   node web/validate-gltf.mjs FILE.glb... [--json]
// Prints one line per file (errors, warnings, infos, hints; the first issues when any) and exits
// 1 unless every file has 0 errors and 0 warnings (77 when the validator is not installed).
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

let validator;
try {
  validator = createRequire(import.meta.url)('gltf-validator');
} catch {
  console.log('SKIP: gltf-validator is not installed (run `npm ci` in web/; scripts/setup does)');
  process.exit(77);
}

const args = process.argv.slice(2);
const json = args.includes('--json');
const files = args.filter((a) => a !== '--json');
if (files.length === 0) {
  console.error('usage: validate-gltf.mjs FILE.glb... [--json]');
  process.exit(2);
}
let failed = 0;
const reports = [];
for (const file of files) {
  let report;
  try {
    report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
      uri: path.basename(file),
      maxIssues: 50,
      externalResourceFunction: () => Promise.reject(new Error('no external resources')),
    });
  } catch (e) {
    console.log(`FAIL ${file}: ${e.message || e}`);
    ++failed;
    continue;
  }
  const i = report.issues;
  const ok = i.numErrors === 0 && i.numWarnings === 0;
  if (!ok) ++failed;
  reports.push({ file, errors: i.numErrors, warnings: i.numWarnings, infos: i.numInfos,
                 hints: i.numHints, messages: i.messages.slice(0, 5) });
  if (!json) {
    console.log(`${ok ? 'ok  ' : 'FAIL'} ${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ` +
                `${i.numInfos} infos, ${i.numHints} hints`);
    for (const m of i.messages.filter((m) => m.severity <= 1).slice(0, 5))
      console.log(`     ${m.code} ${m.pointer || ''}: ${m.message}`);
  }
}
if (json) console.log(JSON.stringify(reports, null, 2));
process.exit(failed ? 1 : 0);
