# Writes a C++ source holding each template's text, keyed by its file name.
# Called by the build with -DOUT=<file.cpp> -DTEMPLATES=<a|b|...>.
string(REPLACE "|" ";" TEMPLATES "${TEMPLATES}")
set(body "// Generated at build time from templates/: do not edit.\n#include \"emit/codegen/templates.hpp\"\n\nnamespace ambc::emit {\n\nconst std::map<std::string, std::string>& embedded_templates() {\n    static const std::map<std::string, std::string> templates = {\n")
foreach(path ${TEMPLATES})
  get_filename_component(name ${path} NAME)
  file(READ ${path} text)
  # A raw string delimiter that cannot occur in a template.
  string(APPEND body "        {\"${name}\", R\"ambc_template(${text})ambc_template\"},\n")
endforeach()
string(APPEND body "    };\n    return templates;\n}\n\n}  // namespace ambc::emit\n")
file(WRITE ${OUT}.tmp "${body}")
file(RENAME ${OUT}.tmp ${OUT})
