#pragma once

namespace study {

// The text of schemas/scene.schema.json as it was at build time.
const char* scene_schema_text();
// ... of schemas/job.schema.json, drum.schema.json and material.schema.json.
const char* job_schema_text();
const char* drum_schema_text();
const char* material_schema_text();
const char* study_schema_text();
const char* packing_schema_text();

}  // namespace study
