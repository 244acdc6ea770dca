/*
 * cmd_completion.c: drumca completion bash|zsh, the shell completion
 * scripts, written from the settings table (every flag of drumca run, the
 * spellings of its enumerated values) and main.c's table of commands, so
 * that a new setting or command completes without touching a script.
 * cmake --install puts both where bash-completion and zsh look.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "drumca/config.h"
#include "io/settings.h"

static void completion_usage(FILE *out) {
  fputs("usage: drumca completion bash|zsh\n"
        "\n"
        "Prints the completion script of the shell: of the commands, of every\n"
        "option of 'drumca run' and of the values of its named choices. Load\n"
        "it with  source <(drumca completion bash)  or install it as\n"
        "share/bash-completion/completions/drumca or\n"
        "share/zsh/site-functions/_drumca (cmake --install does both).\n",
        out);
}

/* The spellings of setting name's value, blank-separated; false when its
 * values are free (numbers, files). */
static bool put_choices(FILE *out, const char *name) {
  const char *c;
  for (size_t i = 0; (c = drumca_setting_choice(name, i)) != NULL; i++)
    fprintf(out, "%s%s", i ? " " : "", c);
  return drumca_setting_choice(name, 0) != NULL;
}

static void bash_script(const char *const *commands, size_t n) {
  printf(
      "# bash completion for drumca (written by 'drumca completion "
      "bash')\n"
      "_drumca() {\n"
      "  local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]}"
      "\n"
      "  if [ \"$COMP_CWORD\" -eq 1 ]; then\n"
      "    COMPREPLY=($(compgen -W \"");
  for (size_t i = 0; i < n; i++)
    printf("%s%s", i ? " " : "", commands[i]);
  printf(" --help --version\" -- \"$cur\"))\n"
         "    return\n"
         "  fi\n"
         "  case ${COMP_WORDS[1]} in\n"
         "  run)\n"
         "    case $prev in\n");
  const drumca_setting_info *s;
  for (size_t i = 0; (s = drumca_config_setting(i)) != NULL; i++) {
    if (drumca_setting_choice(s->name, 0) == NULL)
      continue;
    printf("    --%s) COMPREPLY=($(compgen -W \"", s->name);
    put_choices(stdout, s->name);
    printf("\" -- \"$cur\")); return ;;\n");
  }
  printf("    --config|--out|--init) COMPREPLY=($(compgen -f -- \"$cur\")); "
         "return ;;\n"
         "    esac\n"
         "    COMPREPLY=($(compgen -W \"--config");
  for (size_t i = 0; (s = drumca_config_setting(i)) != NULL; i++)
    printf(" --%s", s->name);
  printf(" --help\" -- \"$cur\")) ;;\n"
         "  help) COMPREPLY=($(compgen -W \"");
  for (size_t i = 0; i < n; i++)
    printf("%s%s", i ? " " : "", commands[i]);
  printf("\" -- \"$cur\")) ;;\n"
         "  completion) COMPREPLY=($(compgen -W \"bash zsh\" -- \"$cur\")) "
         ";;\n"
         "  *) COMPREPLY=($(compgen -f -- \"$cur\")) ;;\n"
         "  esac\n"
         "}\n"
         "complete -o default -F _drumca drumca\n");
}

/* text inside a single-quoted zsh word and an _arguments description:
 * the quote closed and reopened, brackets and backslashes escaped (a
 * colon ends nothing inside the brackets, nor in a description of
 * _describe), line breaks and runs of blanks one blank. */
static void zsh_text(const char *text) {
  bool blank = false;
  for (const char *p = text; *p != '\0'; p++) {
    if (*p == ' ' || *p == '\n') {
      blank = true;
      continue;
    }
    if (blank)
      putchar(' ');
    blank = false;
    if (*p == '\'')
      fputs("'\\''", stdout);
    else if (*p == '[' || *p == ']' || *p == '\\')
      printf("\\%c", *p);
    else
      putchar(*p);
  }
}

static void zsh_script(const char *const *commands, const char *const *helps,
                       size_t n) {
  printf("#compdef drumca\n"
         "# zsh completion for drumca (written by 'drumca completion zsh')\n"
         "local -a commands\n"
         "commands=(\n");
  for (size_t i = 0; i < n; i++) {
    printf("  '%s:", commands[i]);
    zsh_text(helps[i]);
    printf("'\n");
  }
  printf(")\n"
         "if (( CURRENT == 2 )); then\n"
         "  _describe command commands\n"
         "  return\n"
         "fi\n"
         "case $words[2] in\n"
         "run)\n"
         "  _arguments \\\n"
         "    '--config[read settings from an INI file]:FILE:_files' \\\n");
  const drumca_setting_info *s;
  for (size_t i = 0; (s = drumca_config_setting(i)) != NULL; i++) {
    printf("    '--%s[", s->name);
    zsh_text(s->help);
    printf("]");
    if (strcmp(s->name, "out") == 0) {
      printf(":DIR:_files -/");
    } else if (strcmp(s->name, "init") == 0) {
      printf(":FILE:_files -g \"*.npy\"");
    } else if (s->arg != NULL) {
      printf(":%s:", s->arg);
      if (drumca_setting_choice(s->name, 0) != NULL) {
        printf("(");
        put_choices(stdout, s->name);
        printf(")");
      }
    }
    printf("' \\\n");
  }
  printf("    '--help[show the help]' ;;\n"
         "help) _describe command commands ;;\n"
         "completion) _values shell bash zsh ;;\n"
         "*) _files ;;\n"
         "esac\n");
}

int cli_completion(int argc, char **argv, const char *const *commands,
                   const char *const *helps, size_t n) {
  if (argc == 2 &&
      (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
    completion_usage(stdout);
    return CLI_EXIT_OK;
  }
  if (argc != 2) {
    cli_error("completion takes one shell: bash or zsh (see 'drumca "
              "completion --help')");
    return CLI_EXIT_USAGE;
  }
  if (strcmp(argv[1], "bash") != 0 && strcmp(argv[1], "zsh") != 0) {
    cli_error("completion: '%s' is not one of: bash, zsh", argv[1]);
    return CLI_EXIT_USAGE;
  }
  if (strcmp(argv[1], "bash") == 0)
    bash_script(commands, n);
  else
    zsh_script(commands, helps, n);
  return fflush(stdout) == 0 && !ferror(stdout) ? CLI_EXIT_OK
                                                : CLI_EXIT_FAILURE;
}
