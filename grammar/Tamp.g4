// The grammar of every tampc file kind: stdlib and outlines, teaching programs, domains and
// scenes. It only describes shape; src/frontend/ast_builder.cpp turns the parse tree into the
// AST, and the checker gives names and sorts their meaning. Operator precedence lives here once,
// in the order of the `expr` alternatives (tightest first).
grammar Tamp;

file : decl* EOF ;

// Entry points for text given on the command line (`tampc wp --stmt ... --post ... --decl ...`).
stmtsOnly   : stmtList EOF ;
exprOnly    : expr EOF ;
bindersOnly : binders? EOF ;
variablesOnly : (programVar (',' programVar)*)? EOF ;

decl
  : 'import' STRING ';'                                              # importDecl
  | 'state' name ':' stateSort ';'                                     # stateDecl
  | 'predicate' name '(' params? ')' '=' expr ';'                      # predicateDecl
  | 'function' name '(' params? ')' ':' sort ('=' expr)? ';'           # functionDecl
  | 'axiom' (name ':')? expr ';'                                       # axiomDecl
  | 'action' name '(' params? ')' requiresClause* block                # actionDecl
  | 'outline' name '(' params? ')' block                               # outlineDecl
  | 'program' name '(' params? ')' programVars? requiresClause* ensuresClause* block # programDecl
  | 'procedure' name '(' args=params? ')' ('returns' '(' results=params ')')? requiresClause* ensuresClause* block # procedureDecl
  | 'domain' name '{' domainItem* '}'                                  # domainDecl
  | 'scene' name 'of' name '{' sceneItem* '}'                            # sceneDecl
  ;

stateSort : sort ((',' sort)* '->' sort)? ;
sort      : name QUESTION? ;
params    : param (',' param)* ;
param     : OUT? (name | HOLE) ':' sort ;

// A teaching program's variables of any sort, `var found: Bool, a: Int -> Int` after its
// parameters (an undeclared name it assigns is an Int variable); also `tampc wp --decl`.
programVars : 'var' programVar (',' programVar)* ;
programVar  : (name | HOLE) ':' sort ('->' sort)? ;  // a hole is the checker's error

requiresClause : 'requires' expr ;
ensuresClause  : 'ensures' expr ;

// A block is a list of statements. A simple statement is followed by `;` or ends the list (a
// trailing `;` is optional); statements that end with a keyword or `}` need no separator, and
// stray `;` are allowed. The rule says exactly that, and is LL(1) in every decision: a
// statement that goes on is never a question of how far the next one reaches. Accepting simple
// statements side by side instead would make `f (x)` and `a -b` ambiguous (one statement or two?),
// which ANTLR resolves only by looking ahead to the end of the next statement, at a cost that
// dominated parsing. An intermediate assertion `{P}` is a compound statement: no statement or
// expression starts with `{`, so it keeps every decision LL(1), and it ends with `}`.
block    : '{' stmtList '}' ;
stmtList : (compoundStmt | ';')* (simpleStmt (';' compoundStmt* simpleStmt?)*)? ;

compoundStmt
  : 'foreach' name 'in' sort ('where' expr)? block                     # foreachStmt
  | 'while' 'exists' binders '.' expr block                          # whileStmt
  | when=('before' | 'after') name '(' patterns? ')' block                  # handlerStmt
  | 'if' guardedCommand ('[]' guardedCommand)* 'fi'                  # ifStmt
  | 'do' expr loopAnnotation* '->' stmtList ('[]' guardedCommand)* 'od' # doStmt
  | '{' expr '}'                                                     # assertionStmt
  ;

// `x := e`, `x, y := e, f`, `forall x: S. c ==> f(x) := e` (the quantifier's body extends to
// the `:=`) and action calls `a(x, ?h) where c` all start with an expression; the builder tells
// them apart by what follows it.
simpleStmt
  : 'skip'                                                           # skipStmt
  | 'abort'                                                          # abortStmt
  | 'require' name expr                                              # requireStmt
  | 'assert' expr                                                    # assertStmt
  | expr (',' expr)* (assign=':=' expr (',' expr)* | 'where' expr)?  # exprStmt
  ;

guardedCommand : expr '->' stmtList ;
loopAnnotation
  : 'invariant' expr                                                 # invariantAnnotation
  | 'decreases' expr                                                 # boundAnnotation
  ;
patterns       : pattern (',' pattern)* ;
pattern        : name | HOLE ;

binders : binder (',' binder)* ;
binder  : (name | HOLE) ':' sort ;

expr
  : INT                                                              # intExpr
  | ('true' | 'false')                                               # boolExpr
  | 'none'                                                           # noneExpr
  | HOLE                                                             # holeExpr
  | name (call='(' (expr (',' expr)*)? ')')?                          # nameExpr
  | 'initial' '(' name ')' (call='(' (expr (',' expr)*)? ')')?          # initialExpr
  | '(' expr ')'                                                     # parenExpr
  | op=('!' | '-') expr                                              # unaryExpr
  | expr op=('*' | 'div' | 'mod') expr                              # mulExpr
  | expr op=('+' | '-') expr                                         # addExpr
  | expr op=('==' | '!=' | '<' | '<=' | '>' | '>=') expr             # compareExpr
  | expr '&&' expr                                                   # andExpr
  | expr '||' expr                                                   # orExpr
  | <assoc=right> expr '==>' expr                                    # impliesExpr
  | expr '<==>' expr                                                 # iffExpr
  | quant=('forall' | 'exists') binders '.' expr                     # quantExpr
  // `sum i: Int | lo <= i < hi . e` (Gries's ⟨Σ i: lo ≤ i < hi: e⟩), also prod, count, min, max:
  // the range is an expression, and the builder takes `lo <= i < hi` apart.
  | quant=('sum' | 'prod' | 'count' | 'min' | 'max') name ':' sort '|' expr '.' expr # rangeQuantExpr
  ;

// Domains and scenes (DESIGN.md §6).
domainItem
  : 'region' name ('at' point)? ';'                                    # regionItem
  | 'area' name ';'                                                    # areaItem
  | 'base' name 'in' name ('at' point)? ';'                              # baseItem
  | 'slot' name 'at' name point? ';'                                     # slotItem
  | 'path' name '--' name 'length' signedInt ('crosses' name (',' name)*)? ';' # pathItem
  | 'blocks' name '->' name ';'                                          # blocksItem
  ;
point : '(' signedInt ',' signedInt ')' ;
signedInt : '-'? INT ;

sceneItem
  : 'robot' 'at' name ';'                                              # robotItem
  | 'object' name ('at' name | held='held') objectAttr* ';'              # objectItem
  ;
objectAttr : 'waiting' | name signedInt ;

// Words that are keywords only inside domain and scene blocks stay ordinary names elsewhere:
// `in`, `base`, `region`, `length`, `blocks` and `crosses` are stdlib functions, `robot` is state.
// The range quantifiers' words stay names too (`max(a, b)`, a variable `count`).
name
  : ID | 'in' | 'at' | 'of' | 'region' | 'area' | 'base' | 'slot' | 'path' | 'length'
  | 'crosses' | 'blocks' | 'robot' | 'object' | 'held' | 'waiting'
  | 'sum' | 'prod' | 'count' | 'min' | 'max'
  ;

OUT      : 'out' ;
HOLE     : '?' [a-zA-Z_] [a-zA-Z_0-9]* ;
QUESTION : '?' ;
ID       : [a-zA-Z_] [a-zA-Z_0-9]* ;
INT      : [0-9]+ ;
STRING   : '"' (~["\\\r\n] | '\\' ~[\r\n])* '"' ;

LINE_COMMENT  : '//' ~[\r\n]* -> skip ;
BLOCK_COMMENT : '/*' .*? '*/' -> skip ;
WS            : [ \t\r\n\f]+ -> skip ;

// Never matched by a correct file: they turn lexical mistakes into tokens that the builder
// reports with a precise message instead of ANTLR's generic "token recognition error".
UNTERMINATED_COMMENT : '/*' (~'*' | '*'+ ~[*/])* '*'* EOF ;
UNTERMINATED_STRING  : '"' (~["\\\r\n] | '\\' ~[\r\n])* ;
BAD_CHAR             : . ;
