// Runs the Khronos glTF validator (npm gltf-validator) on one .glb and prints its issue counts
// as JSON; exit status 0 when it reports no errors. Usage:
//   node validate_gltf.mjs PATH/TO/node_modules/gltf-validator FILE.glb
import {readFileSync} from 'node:fs';
import {createRequire} from 'node:module';
import path from 'node:path';

const [moduleDir, file] = process.argv.slice(2);
const require = createRequire(path.resolve(moduleDir, 'package.json'));
const validator = require(path.resolve(moduleDir));
const report = await validator.validateBytes(new Uint8Array(readFileSync(file)));
const issues = report.issues;
console.log(JSON.stringify({
  errors: issues.numErrors,
  warnings: issues.numWarnings,
  infos: issues.numInfos,
  messages: issues.messages.filter((m) => m.severity <= 1).slice(0, 10),
}));
process.exit(issues.numErrors === 0 ? 0 : 1);
