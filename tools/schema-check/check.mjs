// Validates YAML files against a JSON Schema with ajv (an implementation independent of rsim).
// usage: node check.mjs SCHEMA.json FILE.yaml...   exit 0 when every file is valid.
import fs from 'node:fs';
import yaml from 'js-yaml';
import Ajv2020 from 'ajv/dist/2020.js';

const [schemaPath, ...files] = process.argv.slice(2);
if (!schemaPath || files.length === 0) {
  console.error('usage: node check.mjs SCHEMA.json FILE.yaml...');
  process.exit(2);
}
const ajv = new Ajv2020({ allErrors: true, strict: true, allowUnionTypes: true });
const validate = ajv.compile(JSON.parse(fs.readFileSync(schemaPath, 'utf8')));
let failed = 0;
for (const file of files) {
  // JSON_SCHEMA keeps YAML 1.2 core typing (no YAML 1.1 timestamps or sexagesimals).
  const doc = yaml.load(fs.readFileSync(file, 'utf8'), { schema: yaml.CORE_SCHEMA });
  if (validate(doc)) {
    console.log(`ok   ${file}`);
  } else {
    failed += 1;
    console.log(`FAIL ${file}`);
    for (const e of validate.errors) console.log(`     ${e.instancePath || '/'} ${e.message}`);
  }
}
console.log(`${files.length - failed} of ${files.length} files valid against ${schemaPath}`);
process.exit(failed === 0 ? 0 : 1);
