"""Power tables in the layout of report Table 7.1: groups and parts span their axles."""

from crane_model.plots.power import (
    PowerTables,
    format_power_tables,
    power_tables_csv,
    power_tables_html,
)


def _lattice_like():
    single = (0.21, 0.21, 0.26, 0.25, 0.03, 0.02, 0.02)
    return PowerTables(
        tuple(f"Axle {i}" for i in range(1, 8)), single,
        (("carrier tandem 1", (0, 1), 0.42), ("carrier tandem 2", (2, 3), 0.51), ("dolly tandem", (4, 5), 0.05), ("dolly axle 7", (6,), 0.02)),
        (("carrier", (0, 1, 2, 3), 0.93), ("dolly", (4, 5, 6), 0.07)),
        (0.79, 0.82, 0.63, 0.64, 0.44, 0.41, 0.31),
    )


def test_text_table_spans():
    text = format_power_tables(_lattice_like())
    lines = text.splitlines()
    head = lines[1]
    parts = next(ln for ln in lines if ln.startswith("parts"))
    # the carrier share sits centred over axles 1-4, the dolly's over axles 5-7
    carrier_col = parts.index("93 %") + 2
    dolly_col = parts.index("7 %") + 1
    assert head.index("Axle 2") < carrier_col < head.index("Axle 4")
    assert head.index("Axle 5") < dolly_col < head.index("Axle 7") + 6
    assert "79 %" in next(ln for ln in lines if ln.startswith("0 to 5 Hz"))
    assert "21 %" in next(ln for ln in lines if ln.startswith("above 5 Hz"))


def test_html_and_csv():
    t = _lattice_like()
    html = power_tables_html(t, "Carrier vs Dolly")
    assert html.count('colspan="4"') == 1 and html.count('colspan="3"') == 1 and html.count('colspan="2"') == 3
    assert "Carrier vs Dolly" in html
    csv = power_tables_csv(t).splitlines()
    assert csv[0].startswith("axle,share,group") and len(csv) == 8
    assert csv[7].split(",")[2] == '"dolly axle 7"'
