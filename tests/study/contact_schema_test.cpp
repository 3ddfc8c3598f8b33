// The schemas' contact model names and settings against the one table of contact models
// (contact/model_table.h): a model added to the table but not to a schema (or the other way round)
// could not be chosen, or would be accepted and then refused.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "contact/model_table.h"
#include "study/embedded_schemas.h"

namespace {

using nlohmann::json;

template <class Table>
std::set<std::string> table_names() {
  return {Table::kNames.begin(), Table::kNames.end()};
}

std::set<std::string> schema_enum(const json& contact, const std::string& key) {
  EXPECT_TRUE(contact["properties"].contains(key)) << key;
  std::set<std::string> names;
  for (const auto& name : contact["properties"][key]["enum"]) names.insert(name.get<std::string>());
  return names;
}

const json& scene_contact() {
  static const json contact = json::parse(study::scene_schema_text())["properties"]["contact"];
  return contact;
}

const json& job_contact() {
  static const json contact = json::parse(study::job_schema_text())["properties"]["contact"];
  return contact;
}

TEST(ContactSchema, SceneEnumsEqualTheModelTable) {
  ASSERT_TRUE(scene_contact().is_object()) << "scene schema: no properties/contact";
  EXPECT_EQ(schema_enum(scene_contact(), "normal"), table_names<contact::NormalModels>());
  EXPECT_EQ(schema_enum(scene_contact(), "tangential"), table_names<contact::TangentialModels>());
  EXPECT_EQ(schema_enum(scene_contact(), "rolling"), table_names<contact::RollingModels>());
  EXPECT_EQ(schema_enum(scene_contact(), "cohesion"), table_names<contact::CohesionModels>());
}

TEST(ContactSchema, DrumJobEnumsEqualTheModelTable) {
  ASSERT_TRUE(job_contact().is_object()) << "job schema: no properties/contact";
  EXPECT_EQ(schema_enum(job_contact(), "normal"), table_names<contact::NormalModels>());
  EXPECT_EQ(schema_enum(job_contact(), "tangential"), table_names<contact::TangentialModels>());
  // A drum job names its rolling model only beside a rolling friction > 0; no friction means
  // rolling model none.
  std::set<std::string> rolling = schema_enum(job_contact(), "rolling_model");
  EXPECT_FALSE(rolling.contains("none"));
  rolling.insert("none");
  EXPECT_EQ(rolling, table_names<contact::RollingModels>());
  EXPECT_EQ(schema_enum(job_contact(), "cohesion"), table_names<contact::CohesionModels>());
}

TEST(ContactSchema, SceneContactHasEveryModelSettingWithItsType) {
  contact::ModelParams params;
  std::size_t keys = 0;
  params.for_each_key([&](std::string_view key, auto& value) {
    ++keys;
    const std::string name(key);
    ASSERT_TRUE(scene_contact()["properties"].contains(name)) << name;
    const json& property = scene_contact()["properties"][name];
    const bool is_bool = std::is_same_v<std::remove_reference_t<decltype(value)>, bool>;
    EXPECT_EQ(property.value("type", ""), is_bool ? "boolean" : "number") << name;
  });
  EXPECT_GE(keys, 8u);  // hooke 4, hertz 2, the three rolling models' torsion_torque
}

}  // namespace
