// sphDictionary: prints, queries and edits dictionaries, as OpenFOAM's foamDictionary.
//
//   sphDictionary system/controlDict                      the whole file, expanded
//   sphDictionary system/controlDict -entry endTime -value
//   sphDictionary system/sphSolution -entry pressureSolver -keywords
//   sphDictionary system/controlDict -set "endTime=2"    rewrites the file atomically
//
// Edits (-set, -remove) read the file with its #include lines and $macros kept as written,
// so that rewriting it changes only the entry edited (foamDictionary expands them unless
// told -disableFunctionEntries).
#include "core/Args.h"
#include "core/DictionaryQuery.h"

#include <iostream>

int main(int argc, char* argv[]) {
    using namespace spindrift;
    Args args(argc, argv, "sphDictionary",
              "Print, query or edit an OpenFOAM-syntax dictionary (as foamDictionary). Without "
              "options, prints the dictionary with #include, $macros and #eval resolved.");
    args.disableBanner();  // scripts read the output
    args.noTimeOptions();
    args.addArgument("file", "the dictionary file");
    args.addOption("entry", "KEY", "select this entry (a path a/b/c, or a.b.c)");
    args.addFlag("value", "with -entry: print only the value");
    args.addFlag("keywords", "print the keywords of the dictionary (or of the -entry)");
    args.addFlag("expand", "print the whole dictionary, expanded (the default output)");
    args.addFlag("disableFunctionEntries", "read without resolving #include, $macros and #eval");
    args.addOption("set", "KEY=VALUE",
                   "set an entry and rewrite the file atomically, keeping its #include lines "
                   "and $macros");
    args.addOption("remove", "KEY", "remove an entry and rewrite the file atomically");
    return runApplication(args, [&] {
        const std::filesystem::path file = args.argument(0);
        const auto option = [&](const char* name) {
            return args.found(name) ? std::optional<std::string>(args.get(name)) : std::nullopt;
        };
        if (args.found("set") || args.found("remove")) {
            if (args.found("entry") || args.found("keywords") || args.found("expand")) {
                throw Error(
                    "-set and -remove write the file: expected no -entry, -keywords or "
                    "-expand with them");
            }
            editDictionaryFile(file, option("set"), option("remove"));
            return;
        }
        const DictionaryQuery query{option("entry"), args.found("value"), args.found("keywords")};
        query.print(Dictionary::read(file, ReadOptions{!args.found("disableFunctionEntries")}),
                    std::cout);
    });
}
