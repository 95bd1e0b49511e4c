#pragma once
// A fake `automode` for the tests of the scripts that drive it (scripts/reproduce-paper, the
// Slurm templates): a small bash script, where no real simulation is needed.
#include <filesystem>
#include <fstream>
#include <string>

namespace automode::testing {

// A fake automode: --version names FAKE_COMMIT (default 40 zeros); a race prints a fixed best
// PFSM; an EvoStick design writes a genome; a run prints one score per run, a function of its
// seed. Every call is appended to `dir`/calls.log (reproduce-paper runs a copy of the script).
// A race appends a line to its --journal (or --resume) file. With FAKE_STOP set, a race or an
// EvoStick design stops as an interrupted one does (exit 130), leaving that journal line or
// the design's checkpoint (OUT.checkpoint.json), which a finished design removes. With
// FAKE_FAIL_RUN set, every assessment run (run, evostick run) fails; with FAKE_FAIL_RACE, every
// race exits 2 after its journal line. With FAKE_BLOCK set, a
// race writes its journal line and its pid to `dir`/blocked.pid, then waits (at most 120 s)
// for SIGINT or SIGTERM, on which it takes half a second to stop, as a race finishing its
// journal would, appends "stopped SIGNAL" to `dir`/blocked.log and exits 128 + the signal.
inline std::string write_fake_automode(const std::string& dir) {
  const std::string path = dir + "/fake-automode";
  std::ofstream f(path);
  f << "#!/usr/bin/env bash\n"
       "echo \"$*\" >> '" +
           dir +
           "/calls.log'\n"
           "seed=0 runs=1 out=\"\" journal=\"\"\n"
           "args=(\"$@\")\n"
           "for ((i = 0; i < ${#args[@]}; i++)); do\n"
           "  case \"${args[i]}\" in --seed) seed=${args[i+1]} ;; --runs) runs=${args[i+1]} ;; "
           "--out) out=${args[i+1]} ;; --journal|--resume) journal=${args[i+1]:-} ;; esac\n"
           "done\n"
           "case \"$1\" in\n"
           "  --version) echo \"automode 0.1.0 (commit "
           "${FAKE_COMMIT:-0000000000000000000000000000000000000000})\" ;;\n"
           "  race) [[ -z \"$journal\" ]] || echo '{\"experiment\": 1}' >> \"$journal\"\n"
           "    [[ -z \"${FAKE_STOP:-}\" ]] || exit 130\n"
           "    [[ -z \"${FAKE_FAIL_RACE:-}\" ]] || exit 2\n"
           "    if [[ -n \"${FAKE_BLOCK:-}\" ]]; then\n"
           "      trap 'kill $! 2>/dev/null; sleep 0.5; echo stopped TERM >> \"" +
           dir +
           "/blocked.log\"; exit 143' TERM\n"
           "      trap 'kill $! 2>/dev/null; sleep 0.5; echo stopped INT >> \"" +
           dir +
           "/blocked.log\"; exit 130' INT\n"
           "      sleep 120 &\n"
           "      echo $$ > '" +
           dir + "/blocked.pid.tmp'; mv '" + dir + "/blocked.pid.tmp' '" + dir +
           "/blocked.pid'\n"
           "      wait\n"
           "      exit 1\n"
           "    fi\n"
           "    printf '# Best configurations as commandlines (first number is the "
           "configuration "
           "ID)\\n1  --nstates 1 --s0 0 --rwm0 50\\n' ;;\n"
           "  evostick) if [[ \"$2\" == design ]]; then\n"
           "      [[ -z \"${FAKE_STOP:-}\" ]] || { echo '{}' > \"$out.checkpoint.json\"; exit 130; "
           "}\n"
           "      echo genome > \"$out\"; rm -f \"$out.checkpoint.json\"; else\n"
           "      [[ -z \"${FAKE_FAIL_RUN:-}\" ]] || exit 3\n"
           "      for ((k = 0; k < runs; k++)); do echo \"0.$(( (seed + k) % 97 ))\"; done; fi ;;\n"
           "  run) [[ -z \"${FAKE_FAIL_RUN:-}\" ]] || exit 3\n"
           "    for ((k = 0; k < runs; k++)); do echo \"0.$(( (seed + k) % 89 ))\"; done ;;\n"
           "esac\n";
  f.close();
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path;
}

}  // namespace automode::testing
