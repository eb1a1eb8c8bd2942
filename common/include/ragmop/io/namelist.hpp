// Legacy RAGMOP namelist decks: `$INPUT ... $END` (manual §9.4.2) -> case JSON.
//
// Why: the 1972 program read its whole case from one Fortran V NAMELIST group per case
// (§9.4.2, "Namelist Input"); analysts still hold decks in that form, and Figure 9-23 of
// the manual echoes the sample problem's inputs in it. architecture.md §6 asks that such
// a deck import to the case JSON of configs/schema/case-format.md.
//
// Two layers:
//  * parse_deck: the §9.4.2 syntax. Groups `$INPUT` / `$INPUT2` ... `$END` (also the
//    Fortran 90 `&INPUT ... /` and `&END`); `NAME = v1, v2,` fills consecutive elements;
//    `NAME(5) = v,` starts at element 5; `CAO(1,2) = ...` starts at (1,2) and fills in
//    Fortran (column-major) order; `K*value` repeats (rule 3b, blanks around `*` as in the
//    manual's own example); reals with E or D exponents (rule 9); integers for names
//    beginning I-N (rule 6); Hollerith text for HEAD ('...' or nH...). Data may continue
//    over lines (rule 8); a line end separates values. Comments do not exist in namelist
//    input: lines outside a group are skipped, as the 1108's NAMELIST READ skipped records
//    until `$INPUT` (a skipped line that contains '=' is warned about). Every variable is
//    checked against the table of Tables 9-9..9-11 / §9.2 (dimension, type); errors carry
//    line and column and are collected all at once.
//  * import_deck: presets of Section IX for everything not given, English -> SI units
//    (core/units.hpp exact factors), assembly in the schema's layout (blocks at their
//    presets omitted), then ragmop::validate_case; each validation problem is reported
//    against the namelist variable (and deck position) it came from.
//
// Spellings: the OCR'd manual prints the letter O as Ø (CAØ, WØ1, NØEVNT); names are
// case-insensitive, Ø/ø read as O and, since no RAGMOP name contains the digit zero,
// a 0 in a name is read as O too (CA0, W01, N0EVNT). Canonical names use O.
#pragma once

#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace ragmop::namelist {

struct SourcePos {
    int line = 0;    // 1-based; 0 = not from the deck (a preset)
    int column = 0;  // 1-based
};

struct Diagnostic {
    SourcePos pos;
    std::string message;
    bool warning = false;
};

// "deck.txt:12:8: message", "deck.txt:12:8: warning: message"; "deck.txt: message" for
// a diagnostic without position.
std::string format_diagnostic(const std::string& source, const Diagnostic& d);

enum class VarType { Integer, Real, Text };

// One namelist input of Tables 9-9..9-11 / §9.2.
struct VariableSpec {
    std::string_view name;     // canonical spelling (letter O for the manual's Ø)
    VarType type;
    int dim1 = 1, dim2 = 1;    // declared dimension; (1,1) scalar. Fortran storage order.
    std::string_view unit;     // the manual's input unit ("lbm", "lbf", "ft/s", "m", "deg", ...)
    double to_si = 1.0;        // factor to the case JSON unit (exact, core/units.hpp)
    double preset = 0.0;       // Section IX preset of every element (see element_preset)
    std::string_view maps_to;  // where it goes in the case JSON
    std::string_view ignored;  // non-empty: accepted, ignored (warned when not at its preset) because ...
    int size() const { return dim1 * dim2; }
    bool is_array() const { return size() > 1; }
};

// The whole table, in alphabetical order.
std::span<const VariableSpec> variable_table();

// Looks a name up in any accepted spelling (case-insensitive, Ø/0 for O, the aliases
// HEADWIND, GAFPCT, HMIN, NOEVT, DELVS of the tables). nullptr if unknown.
const VariableSpec* find_variable(std::string_view name);

// The preset of element `flat` (0-based, column-major): spec.preset except STEP (1 s for
// the first event, 8 s after), KCDPHI (1,2,3,4,0...) and PSIREQ (7876.4195, 0, 6470762).
double element_preset(const VariableSpec& spec, int flat);

// One variable as assigned in a group: every element, preset-filled, with what the deck set.
struct Variable {
    const VariableSpec* spec = nullptr;
    std::vector<double> values;       // spec->size(), column-major, presets where not given
    std::vector<char> given;          // 1 where the deck set the element
    std::vector<SourcePos> where;     // position of the constant that set each element
    std::string text;                 // Text variables (HEAD)
    SourcePos first;                  // first assignment (the name)

    // 1-based Fortran subscripts.
    double at(int i, int j = 1) const { return values[static_cast<std::size_t>((i - 1) + (j - 1) * spec->dim1)]; }
    bool is_given(int i, int j = 1) const { return given[static_cast<std::size_t>((i - 1) + (j - 1) * spec->dim1)] != 0; }
    SourcePos pos(int i, int j = 1) const { return where[static_cast<std::size_t>((i - 1) + (j - 1) * spec->dim1)]; }
    bool any_given() const;
};

Variable preset_variable(const VariableSpec& spec);

struct Group {
    std::string name;                        // without '$' / '&', upper case ("INPUT", "INPUT2")
    SourcePos pos;                           // of the '$'
    std::map<std::string, Variable> vars;    // canonical name -> assignments ($INPUT only)
};

struct Deck {
    std::vector<Group> groups;               // every group in deck order
    std::vector<Diagnostic> diagnostics;     // errors and warnings, in deck order
    bool ok() const;                         // no errors
};

// Tokenizes and parses a whole deck; positions are reported with format_diagnostic.
Deck parse_deck(std::string_view text);

struct ImportOptions {
    // 1-based case ($INPUT group) to import; groups 1..case_number are applied in turn,
    // each changing the preceding case (§9.4.2: "Multiple case data is made up of the
    // variables desired to be changed"). 0 = case 1, with a warning when there are more.
    int case_number = 0;
    std::string source = "deck";             // deck name for messages and the description
};

struct ImportResult {
    nlohmann::ordered_json case_json;        // the case in the schema's key order (null when the deck did not parse)
    std::vector<Diagnostic> diagnostics;     // parse errors, import errors, validation problems, warnings
    int case_count = 0;                      // $INPUT groups in the deck
    bool ok() const;                         // a valid case was produced
};

ImportResult import_deck(std::string_view text, const ImportOptions& options = {});

// Reads the file (an unreadable file is one error) and imports it; options.source is
// replaced by the path.
ImportResult import_deck_file(const std::string& path, ImportOptions options = {});

}  // namespace ragmop::namelist
