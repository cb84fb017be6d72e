// The top level of a spec: the order its sections are read in, its name,
// dofs and parameters; and the front end's interface, reading a file.
#include "frontend/spec_reader.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>

#include "frontend/reader_core.hpp"

namespace ambc::spec::detail {

void SpecReader::read_spec(const YAML::Node& root) {
    const Fields top = read_fields(root, "spec", top_level_keys);
    const SourceLocation root_where = location(root);
    actuator_.where = root_where;
    require(top, "name", "spec", root_where);
    require(top, "dofs", "spec", root_where);
    require(top, "poles", "spec", root_where);

    if (const Field* f = top.find("name")) read_name(*f);
    if (const Field* f = top.find("title"))
        if (auto title = read_string(*f)) actuator_.title = *title;

    constant_scope_.values = builtin_constants();
    constant_scope_.unavailable["theta"] = "theta is a pole's angle: only gap, area and turns can use it";

    // Dof names first: parameters must not shadow them, while dof
    // nominals may use parameters.
    std::optional<YAML::Node> dofs;
    if (const Field* f = top.find("dofs")) {
        dofs = read_list(*f);
        if (dofs && dofs->size() == 0) error(location(*f), "'dofs' is empty: the actuator needs at least one dof");
        if (dofs && dofs->size() > max_dofs)
            error(location(*f), fmt::format("'dofs' lists {} dofs: at most {} (a rigid rotor has six)", dofs->size(), max_dofs));
    }
    std::vector<DofEntry> dof_entries;
    if (dofs) dof_entries = read_dof_names(*dofs);

    if (const Field* f = top.find("parameters")) read_parameters(*f);

    read_dof_details(dof_entries);

    pole_scope_ = constant_scope_;
    for (const auto& dof : actuator_.dofs) {
        pole_scope_.values[dof.name] = dof.symbol;
        pole_scope_.unavailable.erase(dof.name);
    }
    pole_scope_.unavailable.erase("theta");

    if (const Field* f = top.find("pole_defaults")) read_pole_defaults(*f);
    if (const Field* f = top.find("poles")) {
        read_poles(*f);
    } else {
        poles_complete_ = false;
        gaps_complete_ = false;
    }

    const Field* iron = top.find("iron");
    if (iron) read_iron(*iron);  // before circuits: they inherit its back_iron and journal
    if (const Field* f = top.find("fringing")) read_fringing(*f);
    if (const Field* f = top.find("leakage")) read_leakage(*f);
    read_circuits(top.find("circuits"), top.find("poles"));
    read_coils(top.find("coils"));
    read_linearization(top.find("linearization"), top.find("faults"), root_where);
    if (const Field* f = top.find("inverse")) read_inverse(*f);
    if (dofs) check_dofs_used();
    read_electrical(top, root_where);
    if (const Field* f = top.find("geometry")) read_geometry(*f);
    warn_about_repeated_poles();
}

void SpecReader::read_name(const Field& field) {
    const auto name = read_string(field);
    if (!name) return;
    if (!check_identifier(*name, location(field))) return;
    if (runtime_names().count(*name) != 0) {
        error(location(field), "'" + *name + "' is a name of the ambc runtime and cannot be the spec's name");
        return;
    }
    actuator_.name = *name;
}

// Pass one over `dofs`: names and symbols, so that parameters can be
// checked against them.
std::vector<DofEntry> SpecReader::read_dof_names(const YAML::Node& dofs) {
    std::vector<DofEntry> entries;
    std::set<std::string> seen;
    for (const auto& entry : dofs) {
        // Nodes are bound once, never assigned: yaml-cpp's assignment
        // overwrites the node referred to.
        std::optional<YAML::Node> name_node;
        if (entry.IsScalar()) {
            name_node.emplace(static_cast<const YAML::Node&>(entry));
        } else if (entry.IsMap()) {
            entries.push_back(DofEntry{read_fields(entry, "dof", dof_keys), std::nullopt});
            const Field* name = entries.back().fields.find("name");
            if (name == nullptr) {
                require(entries.back().fields, "name", "dof", location(entry));
                continue;
            }
            if (!name->value.IsScalar()) {
                error(location(*name), "expected a string for 'name', got " + kind_of(name->value));
                continue;
            }
            name_node.emplace(name->value);
        } else {
            error(location(entry), "expected a dof name or map for each entry of 'dofs', got " + kind_of(entry));
            continue;
        }
        const std::string name = name_node->Scalar();
        const SourceLocation where = location(*name_node);
        if (!check_name(name, where, "dof")) {
            constant_scope_.broken.insert(name);  // its uses would only repeat the error
            continue;
        }
        if (!seen.insert(name).second) {
            error(where, "duplicate dof '" + name + "'");
            continue;
        }
        ir::Dof dof;
        dof.name = name;
        dof.symbol = GiNaC::realsymbol(name);
        dof.nominal = 0;
        dof.where = location(entry);
        if (entry.IsMap()) entries.back().dof_index = actuator_.dofs.size();
        actuator_.dofs.push_back(dof);
        constant_scope_.unavailable[name] = "this value must be constant, and '" + name + "' is a dof";
    }
    return entries;
}

// Pass two: nominal values and kinds, which may use parameters.
void SpecReader::read_dof_details(const std::vector<DofEntry>& entries) {
    for (const auto& entry : entries) {
        const Fields& fields = entry.fields;
        ir::Dof* dof = entry.dof_index ? &actuator_.dofs[*entry.dof_index] : nullptr;
        if (const Field* f = fields.find("nominal")) {
            const auto nominal = read_constant(*f, dof ? "nominal of dof '" + dof->name + "'" : "");
            if (nominal && dof) dof->nominal = *nominal;
        }
        if (const Field* f = fields.find("kind")) {
            const auto kind = read_string(*f);
            if (!kind) continue;
            if (*kind == "translation") {
                if (dof) dof->kind = ir::DofKind::translation;
            } else if (*kind == "rotation") {
                if (dof) dof->kind = ir::DofKind::rotation;
            } else {
                error(location(*f), "expected 'translation' or 'rotation' for 'kind', got '" + *kind + "'");
            }
        }
    }
}

void SpecReader::read_parameters(const Field& field) {
    const auto map = read_map(field);
    if (!map) return;
    // A name defined further down is known to exist; saying so beats
    // "undefined name". One scope holds every name not yet defined, each
    // removed as its definition is reached, so that the whole map costs
    // linear time (a copy of the scope per parameter made 10,000 of them
    // take 53 s).
    NameScope later;
    later.parent = &constant_scope_;
    for (const auto& entry : *map)
        if (entry.first.IsScalar())
            later.unavailable.emplace(entry.first.Scalar(), "parameter '" + entry.first.Scalar() + "' is defined after this one");

    std::set<std::string> defined;
    for (const auto& entry : *map) {
        const YAML::Node& key = entry.first;
        if (!key.IsScalar()) {
            error(location(key), "expected a parameter name, got " + kind_of(key));
            continue;
        }
        const std::string name = key.Scalar();
        const SourceLocation where = location(key);
        later.unavailable.erase(name);
        if (!check_name(name, where, "parameter")) {
            constant_scope_.broken.insert(name);  // its uses would only repeat the error
            continue;
        }
        if (!defined.insert(name).second) {
            error(where, "duplicate parameter '" + name + "'");
            continue;
        }
        if (std::any_of(actuator_.dofs.begin(), actuator_.dofs.end(), [&](const ir::Dof& d) { return d.name == name; })) {
            error(where, "parameter '" + name + "' would shadow dof '" + name + "'");
            continue;
        }

        NameScope scope;
        scope.parent = &later;
        scope.unavailable[name] = "a parameter cannot use itself";

        const Field value_field{name, key, entry.second};
        std::optional<ex> value;
        if (const auto text = read_expression_text(value_field)) value = evaluate(*text, scope, "parameter '" + name + "'");
        if (!value) {
            constant_scope_.broken.insert(name);
            continue;
        }
        constant_scope_.values[name] = *value;
        actuator_.parameters.push_back(ir::Parameter{name, *value, entry.second.Scalar(), where});
    }
}

void SpecReader::check_dofs_used() {
    if (!gaps_complete_) return;  // the dof may be in the gap that failed
    for (const auto& dof : actuator_.dofs) {
        const bool used = std::any_of(actuator_.poles.begin(), actuator_.poles.end(),
                                      [&](const ir::Pole& pole) { return pole.gap.has(dof.symbol); });
        if (!used) error(dof.where, "dof '" + dof.name + "' does not appear in any pole's gap");
    }
}

}  // namespace ambc::spec::detail

namespace ambc::spec {

ir::Actuator read_spec_text(const std::string& text, const std::string& file_name) {
    if (text.size() > max_spec_file_bytes)
        throw SpecError(SourceLocation{file_name, 0, 0}, fmt::format("cannot read spec file: {} bytes, more than the {} a spec may have",
                                                                     text.size(), max_spec_file_bytes));
    return detail::SpecReader(text, file_name).read();
}

ir::Actuator read_spec_file(const std::string& path) {
    const auto fail = [&](const std::string& reason) -> ir::Actuator {
        throw SpecFileError(SourceLocation{path, 0, 0}, "cannot read spec file: " + reason);
    };
    // Opened without blocking, so that a FIFO with no writer is refused
    // instead of waiting forever; only a regular file's size is known before
    // reading, and /dev/zero never ends.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        const int error = errno;
        switch (error) {
            case ENOENT: return fail(path.empty() ? "no file name given" : "no such file");
            case EACCES: return fail("permission denied");
            case ELOOP: return fail("too many levels of symbolic links (a link loop?)");
            case ENOTDIR: return fail("a component of the path is not a directory");
            case ENAMETOOLONG: return fail("file name too long");
            default: return fail(std::strerror(error));
        }
    }
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat info {};
    if (::fstat(fd, &info) != 0) return fail(std::strerror(errno));
    if (S_ISDIR(info.st_mode)) return fail("it is a directory");
    if (S_ISFIFO(info.st_mode)) return fail("it is a FIFO (a pipe), not a regular file");
    if (S_ISCHR(info.st_mode) || S_ISBLK(info.st_mode)) return fail("it is a device, not a regular file");
    if (!S_ISREG(info.st_mode)) return fail("not a regular file");
    // A file too large is a spec past a limit (exit 2, as every limit), not an
    // unreadable file (exit 1): the same error read_spec_text gives.
    if (info.st_size > static_cast<off_t>(max_spec_file_bytes))
        throw SpecError(SourceLocation{path, 0, 0}, fmt::format("cannot read spec file: {} bytes, more than the {} a spec may have",
                                                                info.st_size, max_spec_file_bytes));
    std::string text(static_cast<std::size_t>(info.st_size), '\0');
    std::size_t got = 0;
    while (got < text.size()) {
        const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return fail(std::strerror(errno));
        if (n == 0) break;  // shrank while being read
        got += static_cast<std::size_t>(n);
    }
    text.resize(got);
    return read_spec_text(text, path);
}

}  // namespace ambc::spec

