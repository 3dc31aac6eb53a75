"""The verdict both differential tests end with (wp_smt2_agreement.py, wp_forms_agreement.py):
every disagreement printed, a count, and failure when there is a disagreement or when too few
obligations were decided by both sides for the comparison to mean anything."""


def report(problems, compared, decided):
    for p in problems:
        print(p)
    print(f"{compared} obligations compared, {decided} decided by both, {len(problems)} disagreements")
    if compared == 0 or decided < compared * 3 // 4:
        print("too few obligations decided for the comparison to mean anything")
        return 1
    return 1 if problems else 0
