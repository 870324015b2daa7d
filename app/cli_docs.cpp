// SPDX-License-Identifier: MIT
#include "app/cli_docs.h"

#include <cstdio>
#include <sstream>
#include <string_view>
#include <vector>

#include "app/exit_codes.h"
#include "base/version.h"

#if XANIM_HAVE_RENDER
#include "render/versions.h"
#endif

namespace xanim::app {
namespace {

// The commands a user sees: subcommands with a group (CLI11 hides those with an empty one).
std::vector<const CLI::App*> visible_commands(const CLI::App& app) {
  return app.get_subcommands([](const CLI::App* sub) { return !sub->get_group().empty(); });
}

std::vector<const CLI::Option*> visible_options(const CLI::App& app) {
  return app.get_options([](const CLI::Option* o) { return !o->get_group().empty(); });
}

// Text for roff: backslashes escaped, hyphens made unbreakable minus signs (so flags copy and
// search as typed), a line that would start with a control character guarded.
std::string roff(std::string_view text) {
  std::string out;
  bool line_start = true;
  for (const char c : text) {
    if (line_start && (c == '.' || c == '\'')) out += "\\&";
    if (c == '\\') {
      out += "\\e";
    } else if (c == '-') {
      out += "\\-";
    } else {
      out += c;
    }
    line_start = c == '\n';
  }
  return out;
}

// "--size", "-h,--help": every name of a non-positional option.
std::string option_names(const CLI::Option& o) {
  std::string names;
  for (const std::string& s : o.get_snames()) names += (names.empty() ? "-" : ", -") + s;
  for (const std::string& l : o.get_lnames()) names += (names.empty() ? "--" : ", --") + l;
  return names;
}

// As CLI11's help formatter decides whether to print a value's type: a flag has none.
bool takes_value(const CLI::Option& o) {
  return o.get_type_size() != 0;
}

// "xanim farm slurm": the command's path from the top.
std::string command_path(const CLI::App& app) {
  std::string path = app.get_name();
  for (const CLI::App* p = app.get_parent(); p != nullptr; p = p->get_parent()) {
    path = (p->get_parent() == nullptr ? std::string("xanim") : p->get_name()) + " " + path;
  }
  return path;
}

void man_command(std::ostringstream& o, const CLI::App& command) {
  const std::vector<const CLI::App*> subs = visible_commands(command);
  std::string synopsis = command_path(command) + (subs.empty() ? "" : " COMMAND") + " [OPTIONS]";
  for (const CLI::Option* p : command.get_options()) {
    if (!p->get_positional() || p->get_group().empty()) continue;
    synopsis += " " + std::string(p->get_required() ? "" : "[") + p->get_name(true) +
                (p->get_required() ? "" : "]");
  }
  o << ".SS \"" << roff(synopsis) << "\"\n" << roff(command.get_description()) << "\n";
  for (const CLI::Option* opt : visible_options(command)) {
    o << ".TP\n";
    if (opt->get_positional()) {
      o << "\\fI" << roff(opt->get_name(true)) << "\\fR";
    } else {
      o << "\\fB" << roff(option_names(*opt)) << "\\fR";
      if (takes_value(*opt)) o << " \\fI" << roff(opt->get_type_name()) << "\\fR";
    }
    if (!opt->get_default_str().empty()) o << " (default " << roff(opt->get_default_str()) << ")";
    if (opt->get_required()) o << " (required)";
    o << "\n" << roff(opt->get_description()) << "\n";
  }
  if (const std::string footer = command.get_footer(); !footer.empty()) {
    o << ".PP\n" << roff(footer) << "\n";
  }
  for (const CLI::App* sub : subs) man_command(o, *sub);
}

// The completion table's key of a command: "xanim", "xanim render", "xanim farm slurm" (bash's
// associative arrays take no empty key).
std::string completion_key(const CLI::App& app) {
  if (app.get_parent() == nullptr) return "xanim";
  return completion_key(*app.get_parent()) + " " + app.get_name();
}

void completion_tables(std::ostringstream& subs, std::ostringstream& flags,
                       std::ostringstream& valued, const CLI::App& app) {
  const std::string key = completion_key(app);
  std::string sub_words, flag_words, value_words;
  for (const CLI::App* sub : visible_commands(app)) {
    sub_words += (sub_words.empty() ? "" : " ") + sub->get_name();
  }
  for (const CLI::Option* opt : visible_options(app)) {
    if (opt->get_positional()) continue;
    std::vector<std::string> names;
    for (const std::string& s : opt->get_snames()) names.push_back("-" + s);
    for (const std::string& l : opt->get_lnames()) names.push_back("--" + l);
    for (const std::string& n : names) {
      flag_words += (flag_words.empty() ? "" : " ") + n;
      if (takes_value(*opt)) value_words += " " + n;
    }
  }
  // Names are CLI11 identifiers (letters, digits, '-', '_'): no quoting needed inside "…".
  subs << "    [\"" << key << "\"]=\"" << sub_words << "\"\n";
  flags << "    [\"" << key << "\"]=\"" << flag_words << "\"\n";
  valued << "    [\"" << key << "\"]=\"" << value_words << " \"\n";
  for (const CLI::App* sub : visible_commands(app)) completion_tables(subs, flags, valued, *sub);
}

}  // namespace

std::string version_text() {
  std::string text = "xanim " + version_string();
#if XANIM_HAVE_RENDER
  for (const render::LibraryVersion& library : render::library_versions()) {
    text += "\n" + library.name + " " + library.version;
  }
#endif
  return text;
}

std::string man_page(const CLI::App& app, const std::string& version) {
  std::ostringstream o;
  std::string what = app.get_description();
  if (what.rfind("xanim: ", 0) == 0) what = what.substr(7);
  o << ".\\\" Generated by `xanim --man-page` from the program's own --help text: do not edit.\n"
    << ".TH XANIM 1 \"\" \"xanim " << roff(version) << "\" \"User Commands\"\n"
    << ".SH NAME\nxanim \\- " << roff(what) << "\n"
    << ".SH SYNOPSIS\n.B xanim\n.I command\n[\\fIoptions\\fR] [\\fIarguments\\fR]\n.br\n"
    << ".B xanim \\-\\-version\n.br\n.B xanim\n[\\fIcommand\\fR] \\fB\\-\\-help\\fR\n"
    << ".SH DESCRIPTION\n"
    << roff(
           "xanim plays DirectX .X animation files through a re-implementation of the D3DX9 "
           "animation system, ray-traces each frame with Embree and writes OpenEXR sequences, "
           "preview movies, contact sheets, behaviour pages and image checks against "
           "references.")
    << "\n"
    << ".PP\n"
    << roff(
           "A model or scene argument may also name a bundled scene (spaceport, blending, "
           "priority, pingpong, sequencer, callbacks, clips): xanim render spaceport renders "
           "the installed share/xanim/scenes/spaceport/scene.json.")
    << "\n"
    << ".SH COMMANDS\n";
  for (const CLI::App* sub : visible_commands(app)) man_command(o, *sub);
  struct Code {
    int code;
    const char* meaning;
  };
  const Code codes[] = {
      {kExitOk, "success"},
      {kExitFailed, "a frame failed to render or write; for check, a regression"},
      {kExitUsage,
       "bad command line (unknown flag, bad value, impossible combination), checked "
       "before any work"},
      {kExitInput,
       "the input cannot be used (unreadable or invalid file, unknown set); for "
       "check, a frame or state that could not be compared"},
      {kExitOutput, "an output file or folder cannot be created or written"},
      {kExitInterrupted, "interrupted by SIGINT or SIGTERM (finished frames are kept)"},
      {kExitSubmission, "the batch system refused the submission or could not be asked"},
  };
  o << ".SH \"EXIT STATUS\"\n";
  for (const Code& c : codes) o << ".TP\n.B " << c.code << "\n" << roff(c.meaning) << "\n";
  o << ".SH FILES\n.TP\n.I share/xanim/scenes/\n"
    << roff(
           "The bundled scenes, beside the program's bin/ folder (/usr/share/xanim/scenes/ for "
           "the Debian package).")
    << "\n.TP\n.I lib/xanim/modules/libxanim_oiio.so\n"
    << roff(
           "The OpenImageIO module (textures, PNGs, contact sheets), loaded on first use; "
           "XANIM_IMAGE_MODULE names another.")
    << "\n.SH \"SEE ALSO\"\n"
    << roff(
           "The README (/usr/share/doc/xanim/README.md) documents every command, flag and file "
           "format.")
    << "\n.BR ffmpeg (1),\n.BR oiiotool (1),\n.BR idiff (1),\n.BR sbatch (1)\n";
  return o.str();
}

std::string bash_completion(const CLI::App& app) {
  std::ostringstream subs, flags, valued;
  completion_tables(subs, flags, valued, app);
  std::ostringstream o;
  o << "# bash completion for xanim. Generated by `xanim --bash-completion` from the program's "
       "own\n# command-line set-up: do not edit.\n"
    << "_xanim() {\n"
    << "  local -A subs=(\n"
    << subs.str() << "  )\n"
    << "  local -A flags=(\n"
    << flags.str() << "  )\n"
    << "  local -A valued=(\n"
    << valued.str() << "  )\n"
    << R"(  local cur="${COMP_WORDS[COMP_CWORD]}" cmd=xanim word i
  # The command being typed: the words naming commands, skipping flags and their values.
  for ((i = 1; i < COMP_CWORD; i++)); do
    word="${COMP_WORDS[i]}"
    if [[ "$word" == -* ]]; then
      [[ "$word" != *=* && "${valued[$cmd]}" == *" $word "* ]] && ((i++))
    elif [[ " ${subs[$cmd]} " == *" $word "* ]]; then
      cmd="$cmd $word"
    fi
  done
  COMPREPLY=()
  # A flag's value, or a positional: bash's default (file names) completes it.
  if ((COMP_CWORD > 1)) && [[ "${valued[$cmd]}" == *" ${COMP_WORDS[COMP_CWORD - 1]} "* ]]; then
    return 0
  fi
  if [[ "$cur" == -* ]]; then
    mapfile -t COMPREPLY < <(compgen -W "${flags[$cmd]}" -- "$cur")
  elif [[ -n "${subs[$cmd]}" ]]; then
    mapfile -t COMPREPLY < <(compgen -W "${subs[$cmd]}" -- "$cur")
  fi
  return 0
}
complete -o bashdefault -o default -F _xanim xanim
)";
  return o.str();
}

void add_doc_flags(CLI::App& app, const std::string& version) {
  // Group "" hides them from --help. The lambdas read the app when the flag is parsed, after
  // every command was set up.
  app.add_flag_callback(
         "--man-page",
         [&app, version] {
           std::fputs(man_page(app, version).c_str(), stdout);
           throw CLI::Success();
         },
         "print the man page (roff) and exit")
      ->group("");
  app.add_flag_callback(
         "--bash-completion",
         [&app] {
           std::fputs(bash_completion(app).c_str(), stdout);
           throw CLI::Success();
         },
         "print the bash completion script and exit")
      ->group("");
}

}  // namespace xanim::app
