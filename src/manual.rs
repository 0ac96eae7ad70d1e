//! The command line described for people and shells: the manual pages
//! (`ascent man`, `ascent man --all DIR`: clap_mangen) and the completion
//! scripts (`ascent completions SHELL`: clap_complete), both from the flags
//! of [`crate::command`], so neither can fall behind them.
//!
//! What a shell completes is the flags' own: the possible values of every
//! enumerated flag (the `ValueEnum`s, `--upper` from the core's modes,
//! `--body` from the core's presets), file names for paths, nothing for
//! numbers (`args::completion_hints`). Bash's script gets one addition: the
//! VEHICLE argument offers `*.toml` files and directories (clap's bash
//! script offers the flags there, and file names only through bash's
//! default completion).

use crate::output;
use anyhow::{Context, Result};
use std::path::Path;

/// `ascent completions SHELL`: the script on stdout.
pub fn completions(shell: clap_complete::Shell) -> Result<()> {
    let mut cmd = crate::command();
    let mut buf = Vec::new();
    clap_complete::generate(shell, &mut cmd, "ascent", &mut buf);
    if shell == clap_complete::Shell::Bash {
        buf.extend_from_slice(bash_vehicle_files(&cmd).as_bytes());
    }
    output::write_stdout(&buf)
}

/// `ascent man`: the top-level page on stdout; `ascent man --all DIR`: a
/// page per command written into DIR (`ascent.1`, `ascent-simulate.1`, …),
/// each through the safe outputs (claimed, written whole or not at all).
pub fn man(all: Option<&Path>) -> Result<()> {
    let Some(dir) = all else {
        return output::write_stdout(&render(clap_mangen::Man::new(crate::command()))?);
    };
    // The pages clap_mangen's `generate_to` would write, in its order (the
    // subcommands first), but through `output`. A directory that is not
    // one is refused by the claim of its first page.
    let mut cmd = crate::command().disable_help_subcommand(true);
    cmd.build();
    let mut pages = Vec::new();
    for sub in cmd.get_subcommands().filter(|s| !s.is_hide_set()) {
        pages.push(clap_mangen::Man::new(sub.clone()));
    }
    pages.push(clap_mangen::Man::new(cmd));
    let paths: Vec<_> = pages.iter().map(|p| dir.join(p.get_filename())).collect();
    for path in &paths {
        output::claim(path, output::MAN_PAGE)?;
    }
    for (page, path) in pages.into_iter().zip(&paths) {
        let text = render(page)?;
        let mut out = output::create_for(path, output::MAN_PAGE)?;
        std::io::Write::write_all(&mut out, &text)
            .with_context(|| format!("cannot write {}", crate::message::echo(path.display())))?;
        out.commit()?;
    }
    Ok(())
}

fn render(page: clap_mangen::Man) -> Result<Vec<u8>> {
    let mut buf = Vec::new();
    page.render(&mut buf).context("cannot render the manual page")?;
    Ok(buf)
}

/// The bash addition: a completion function that runs clap's `_ascent` and,
/// for a word that is neither a flag (`-…`: clap's flags) nor a flag's value
/// (clap's values), after a command that takes a VEHICLE, offers the
/// `*.toml` files and the directories instead (`compopt -o filenames`: a
/// directory gets its slash).
fn bash_vehicle_files(cmd: &clap::Command) -> String {
    let mut takes_value = std::collections::BTreeSet::new();
    let mut vehicle = Vec::new();
    for sub in cmd.get_subcommands() {
        if sub.get_positionals().any(|p| p.get_id() == "vehicle") {
            vehicle.push(sub.get_name().to_string());
        }
        for a in sub.get_arguments().filter(|a| !a.is_positional() && a.get_action().takes_values()) {
            takes_value.extend(a.get_long_and_visible_aliases().into_iter().flatten().map(|l| format!("--{l}")));
            takes_value.extend(a.get_short_and_visible_aliases().into_iter().flatten().map(|s| format!("-{s}")));
        }
    }
    let flags = takes_value.into_iter().collect::<Vec<_>>().join("|");
    let vehicle = vehicle.join("|");
    format!(
        r#"
# The VEHICLE argument: *.toml files and directories (added by ascent).
_ascent_vehicle() {{
    _ascent "$@"
    local cur="$2" prev="$3"
    [[ ${{cur}} != -* && ${{COMP_CWORD}} -ge 2 ]] || return 0
    case "${{prev}}" in
        {flags}) return 0 ;;
    esac
    case "${{COMP_WORDS[1]}}" in
        {vehicle}) ;;
        *) return 0 ;;
    esac
    compopt -o filenames 2>/dev/null
    COMPREPLY=( $(compgen -f -X '!*.toml' -- "${{cur}}") $(compgen -d -- "${{cur}}") )
}}
if [[ "${{BASH_VERSINFO[0]}}" -eq 4 && "${{BASH_VERSINFO[1]}}" -ge 4 || "${{BASH_VERSINFO[0]}}" -gt 4 ]]; then
    complete -F _ascent_vehicle -o nosort -o bashdefault -o default ascent
else
    complete -F _ascent_vehicle -o bashdefault -o default ascent
fi
"#
    )
}
