"""Excel workbooks <-> engine graphs: safe formulas, callable functions, sheet!cell errors."""

from thermograph.sheets.excel_print import to_excel
from thermograph.sheets.formula import NameTable, free_names, name_problem, parse_formula
from thermograph.sheets.formula_syntax import MAX_DEPTH, MAX_LENGTH, MAX_NESTING, MAX_TOKENS
from thermograph.sheets.functions import (EXCEL_FUNCTIONS, REGISTRY, FormulaFunction,
                                          FunctionRegistry, register_correlations)
from thermograph.sheets.schema import SHEETS
from thermograph.sheets.template import new_workbook
from thermograph.sheets.workbook import read_workbook, write_workbook

__all__ = ["parse_formula", "to_excel", "free_names", "name_problem", "NameTable",
           "REGISTRY", "FunctionRegistry", "FormulaFunction", "EXCEL_FUNCTIONS",
           "register_correlations", "MAX_LENGTH", "MAX_TOKENS", "MAX_NESTING", "MAX_DEPTH",
           "SHEETS", "read_workbook", "write_workbook", "new_workbook"]
