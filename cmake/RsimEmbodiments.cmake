# One folder per embodiment. A folder DIR/<name>/ holding robot.yaml is an embodiment; each of its
# subfolders holding task.yaml is one of its tasks; every .cc in the folder belongs to it and, for
# each task, defines rsim::embodiments::<name>::<task>::CreateTask and ::CreateExpert. Nothing
# lists embodiments by hand: the registry table is generated from the folders here, at configure
# time (docs/adding-an-embodiment.md).

# rsim_embodiment_folders(<prefix> DIR): sets <prefix>_NAMES (the embodiments under DIR,
# sorted), <prefix>_SOURCES (their .cc files) and, per embodiment, <prefix>_<name>_TASKS. Fails on
# a folder or task name that cannot be a C++ namespace.
function(rsim_embodiment_folders prefix dir)
  file(GLOB _robots CONFIGURE_DEPENDS "${dir}/*/robot.yaml")
  set(_names "")
  set(_sources "")
  foreach(_robot IN LISTS _robots)
    get_filename_component(_folder "${_robot}" DIRECTORY)
    get_filename_component(_name "${_folder}" NAME)
    file(GLOB _task_files CONFIGURE_DEPENDS "${_folder}/*/task.yaml")
    set(_tasks "")
    foreach(_task_file IN LISTS _task_files)
      get_filename_component(_task_folder "${_task_file}" DIRECTORY)
      get_filename_component(_task "${_task_folder}" NAME)
      list(APPEND _tasks ${_task})
    endforeach()
    foreach(_id IN LISTS _name _tasks)
      if(NOT _id MATCHES "^[a-z][a-z0-9_]*$")
        message(FATAL_ERROR "${_folder}: '${_id}' names a C++ namespace (rsim::embodiments::"
                            "<embodiment>::<task>): lower case, digits and _ only")
      endif()
    endforeach()
    if(NOT _tasks)
      message(FATAL_ERROR "${_folder}: an embodiment needs at least one <task>/task.yaml")
    endif()
    list(SORT _tasks)
    set(${prefix}_${_name}_TASKS ${_tasks} PARENT_SCOPE)
    list(APPEND _names ${_name})
    file(GLOB _cc CONFIGURE_DEPENDS "${_folder}/*.cc")
    list(APPEND _sources ${_cc})
  endforeach()
  list(SORT _names)
  set(${prefix}_NAMES ${_names} PARENT_SCOPE)
  set(${prefix}_SOURCES ${_sources} PARENT_SCOPE)
endfunction()

# rsim_embodiment_table(<file> FUNCTION <fn> PREFIX <prefix> [DATA_DIR <dir>] [BASE <fn0>]):
# writes <file>, C++ defining `const rsim::embodiments::Registry& rsim::embodiments::<fn>()`,
# the registry of the embodiments rsim_embodiment_folders(<prefix> ...) found. With DATA_DIR
# their data is read from DIR/<name> instead of the workspace; with BASE the registry also holds
# every embodiment of registry <fn0>().
function(rsim_embodiment_table file)
  cmake_parse_arguments(ARG "" "FUNCTION;PREFIX;DATA_DIR;BASE" "" ${ARGN})
  set(RSIM_TABLE_DECLARATIONS "")
  set(RSIM_TABLE_ROWS "")
  foreach(_name IN LISTS ${ARG_PREFIX}_NAMES)
    set(_data "")
    if(ARG_DATA_DIR)
      set(_data "${ARG_DATA_DIR}/${_name}")
    endif()
    string(APPEND RSIM_TABLE_ROWS "      {\"${_name}\", \"${_data}\", {\n")
    foreach(_task IN LISTS ${ARG_PREFIX}_${_name}_TASKS)
      string(APPEND RSIM_TABLE_DECLARATIONS
             "namespace ${_name}::${_task} {\n"
             "std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec&, const mjModel&);\n"
             "std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext&);\n"
             "}  // namespace ${_name}::${_task}\n")
      string(APPEND RSIM_TABLE_ROWS "          MakeTask(\"${_task}\", &${_name}::${_task}::CreateTask, "
                                    "&${_name}::${_task}::CreateExpert),\n")
    endforeach()
    string(APPEND RSIM_TABLE_ROWS "      }},\n")
  endforeach()
  set(RSIM_TABLE_FUNCTION ${ARG_FUNCTION})
  if(ARG_BASE)
    set(RSIM_TABLE_BASE "const Registry& ${ARG_BASE}();\n")
    set(RSIM_TABLE_START "${ARG_BASE}().embodiments()")
  else()
    set(RSIM_TABLE_BASE "")
    set(RSIM_TABLE_START "")
  endif()
  configure_file("${PROJECT_SOURCE_DIR}/cmake/embodiment_table.cc.in" "${file}" @ONLY)
endfunction()
