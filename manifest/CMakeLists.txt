# rsim::manifest — rSkill manifests, robot descriptions and suites: YAML in, validated types out.
# Depends on rsim::core only.
add_library(rsim_manifest
  compatibility.cc
  field_reader.cc
  manifest.cc
  robot_description.cc
  suite.cc
  vocabulary.cc
  yaml_document.cc
)
add_library(rsim::manifest ALIAS rsim_manifest)
rsim_target_defaults(rsim_manifest)
target_link_libraries(rsim_manifest PUBLIC rsim::core yaml-cpp::yaml-cpp nlohmann_json::nlohmann_json)
