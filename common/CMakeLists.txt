# common: what app/ and reports/ share below them, on Qt Core alone: the errors of user input,
# whole files (one reader, one atomic writer, a folder written whole), JSON and number text,
# the first duplicate key of a JSON text, the name closest to a mistyped one ("did you mean"),
# the float64 codec of stored series, and the build's version.
add_library(koopinv_common STATIC
  errors.cpp
  files.cpp
  json_duplicate_key.cpp
  suggestion.cpp
  version.cpp
)
set_target_properties(koopinv_common PROPERTIES AUTOMOC OFF)
target_include_directories(koopinv_common PUBLIC ${CMAKE_SOURCE_DIR} PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(koopinv_common PUBLIC Qt6::Core Eigen3::Eigen)
add_dependencies(koopinv_common koopinv_version_header)
