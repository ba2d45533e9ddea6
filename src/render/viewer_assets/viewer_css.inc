R"CNV_CSS(
:root {
  --bg: #eef1f5; --panel: #ffffff; --ink: #1d2430; --muted: #5f6b7a; --line: #d9dee6;
  --accent: #1e63c6; --good: #1a7f37; --bad: #c62828; --warn: #b26a00;
  --mono: ui-monospace, "DejaVu Sans Mono", Menlo, Consolas, monospace;
  --sans: system-ui, -apple-system, "Segoe UI", "DejaVu Sans", Roboto, Arial, sans-serif;
}
* { box-sizing: border-box; }
html, body { margin: 0; height: 100%; }
body { font: 13px/1.35 var(--sans); color: var(--ink); background: var(--bg);
  display: grid; grid-template-rows: auto 1fr auto; overflow: hidden; }
header { display: flex; align-items: center; gap: 14px; padding: 8px 16px;
  background: #18202c; color: #f3f5f8; border-bottom: 1px solid #0b0f15; }
header h1 { font-size: 16px; font-weight: 600; margin: 0; white-space: nowrap; overflow: hidden; text-overflow: ellipsis; }
header .meta { color: #aab4c3; font-size: 12px; white-space: nowrap; overflow: hidden; text-overflow: ellipsis; }
header .spacer { flex: 1; }
.badge { display: inline-block; padding: 2px 9px; border-radius: 10px; font-weight: 600; font-size: 12px;
  background: #59636f; color: #fff; letter-spacing: .02em; }
.badge.good { background: var(--good); } .badge.bad { background: var(--bad); } .badge.warn { background: var(--warn); }
main { display: grid; grid-template-columns: minmax(0, 1fr) 360px; min-height: 0; }
#stage { position: relative; min-width: 0; min-height: 0; background: #e3e7ed; }
#view { position: absolute; inset: 0; width: 100%; height: 100%; display: block; cursor: grab; }
#view.dragging { cursor: grabbing; }
.overlay { position: absolute; pointer-events: none; font: 12px var(--mono); color: var(--ink);
  background: rgba(255,255,255,.86); border: 1px solid var(--line); border-radius: 4px; padding: 3px 7px; }
#ov-step { top: 10px; left: 10px; font-weight: 600; }
#ov-mouse { bottom: 10px; right: 10px; }
.overlay:empty { display: none; }
#ov-msg { top: 10px; left: 50%; transform: translateX(-50%); color: var(--bad); display: none; }
aside { overflow-y: auto; background: var(--bg); border-left: 1px solid var(--line); padding: 10px; }
.card { background: var(--panel); border: 1px solid var(--line); border-radius: 6px; margin-bottom: 10px; }
.card h2 { font-size: 11px; text-transform: uppercase; letter-spacing: .07em; color: var(--muted);
  margin: 0; padding: 7px 10px 6px; border-bottom: 1px solid var(--line); font-weight: 600; }
.card .body { padding: 6px 10px 8px; }
/* Fixed columns and wrapping values: no row can widen the table past the panel
   (a long unbreakable row once pushed every right-aligned value off it, issue 23). */
table.kv { width: 100%; border-collapse: collapse; font-size: 12px; table-layout: fixed; }
table.kv td { padding: 1.5px 0; vertical-align: top; overflow-wrap: anywhere; }
table.kv td.k { color: var(--muted); padding-right: 8px; width: 46%; }
table.kv td.v { font-family: var(--mono); text-align: right; }
table.kv tr.sep td { border-top: 1px solid #eef0f3; padding-top: 3px; }
.legend { display: grid; grid-template-columns: 1fr 1fr; gap: 1px 4px; font-size: 12px; }
.legend .item { display: flex; align-items: center; gap: 5px; padding: 2px 3px; line-height: 1.15; border-radius: 4px; user-select: none; }
.legend .item.toggle { cursor: pointer; }
.legend .item.toggle:hover { background: #f0f3f7; }
.legend .item.off { opacity: .35; }
.legend svg { flex: none; }
.legend .hint { color: var(--muted); font-size: 11px; margin-top: 4px; }
.list { font-size: 12px; max-height: 180px; overflow-y: auto; }
.list .row { display: flex; gap: 8px; padding: 2px 4px; border-radius: 3px; cursor: pointer; }
.list .row:hover { background: #f0f3f7; }
.list .row .t { font-family: var(--mono); color: var(--muted); min-width: 52px; text-align: right; }
.list .row.cur { background: #e6effc; }
footer { background: var(--panel); border-top: 1px solid var(--line); padding: 8px 14px 8px; }
.controls { display: flex; align-items: center; gap: 6px; }
button svg { vertical-align: -2px; }
button, select { font: 13px var(--sans); color: var(--ink); background: #f6f8fa; border: 1px solid #c9d1db;
  border-radius: 5px; height: 28px; min-width: 30px; padding: 0 8px; cursor: pointer; }
button:hover, select:hover { background: #eaeef3; }
button.primary { background: var(--accent); border-color: #174d9b; color: #fff; min-width: 64px; font-weight: 600; }
button.primary:hover { background: #1957ad; }
button.on { background: #dbe7f8; border-color: #8fb0e0; }
#slider { flex: 1; margin: 0 8px; accent-color: var(--accent); height: 20px; }
#time { font: 12px var(--mono); min-width: 190px; text-align: right; color: var(--muted); }
#strip { display: block; width: 100%; height: 54px; margin-top: 6px; cursor: pointer; }
label.sel { color: var(--muted); font-size: 12px; display: flex; align-items: center; gap: 4px; }
#help { position: absolute; right: 12px; top: 12px; display: none; pointer-events: auto; font: 12px var(--sans);
  background: rgba(255,255,255,.97); border: 1px solid var(--line); border-radius: 6px; padding: 8px 12px;
  box-shadow: 0 4px 16px rgba(0,0,0,.12); }
#help table td { padding: 1px 6px; } #help kbd { font: 11px var(--mono); background: #f1f3f6; border: 1px solid #ccd3dc;
  border-radius: 3px; padding: 0 4px; }
#selftest-result { display: none; }
/* #canvas=WxH (tests): a fixed stage, so the layout does not depend on the window height */
body.fixed { height: auto; display: block; overflow: visible; }
body.fixed main { grid-template-columns: var(--stage-w) 360px; }
body.fixed #stage { height: var(--stage-h); }
body.fixed aside { height: var(--stage-h); }
)CNV_CSS"
