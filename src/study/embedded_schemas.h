#pragma once

namespace study {

// The text of schemas/scene.schema.json as it was at build time.
const char* scene_schema_text();

}  // namespace study
