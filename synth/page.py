"""The catalogue as one web page: ``DIR/index.html`` beside ``DIR/catalogue.csv``.

The page is self-contained and works offline (its style and script are
inline, nothing is loaded from the network); each row's sketch is the file
``sketches/<id>.svg``, loaded by the script as its row comes near the view
(the rows in or near the first view at once, the others through an
``IntersectionObserver``, whose first call the browser may put off: the
browser's own ``loading=lazy`` is not honoured everywhere, and loading
1 200 drawings at once takes a minute).  It shows

* a summary: the counts of every synthesis stage, rows per family and per
  leg length;
* a table grouped by family (:func:`gapoc.synth.ranking.family`), one
  ``<tr class="row" data-id="<row id>">`` per catalogue row with its sketch,
  structure (the notation to paste into ``gapoc analyze``), joints per leg,
  DOF, over-constraints, κ, actuation, known mechanism, POC sets, assembly
  conditions in words and a link to its mechanism file;
* filters (text, most joints per leg, most over-constraints, largest κ,
  actuators on the base, no parallelogram, no inactive joint, grouping) and sortable columns.

Filters and order are read from the address, query or fragment, with the
names of :data:`PAGE_PARAMETERS` (``index.html?max_kappa=1&base=1#sort=dof``),
and written back to the fragment as they change, so a view can be shared.
``#visible-count`` holds the number of rows shown; ``body[data-ready]`` is
set once the script has run (a test reads both from the DOM).

Examples
--------
>>> row = {"id": "1T0R-0001", "target": "1T0R", "structure": "2-{-P-}", "family": "P",
...        "joints_per_leg": 1, "score": 11, "branch_structures": "P", "dof": 1,
...        "over_constraints": 5, "coupling_degree": 0, "actuation": "P11",
...        "known_mechanism": "", "branch_poc": "[t^1(∥P11); r^0]",
...        "platform_poc": "[t^1; r^0]", "assembly": "general: no relation between branches",
...        "status": "accepted", "mechanism_file": "mechanisms/1T0R-0001.json"}
>>> text = page_html([row], [("1T0R", {"accepted": 1})])
>>> text.count('data-id="1T0R-0001"'), "http" in text.replace("http://www.w3.org", "")
(1, False)
"""

from __future__ import annotations

import html
import re

from .ranking import actuator_distance, parallelograms

__all__ = ["page_html", "PAGE_PARAMETERS", "STAGES", "SEARCHED"]

#: address parameters the page reads: name -> what it sets
PAGE_PARAMETERS = {
    "q": "text that structure, family, POC, known name, variants or special cases must contain",
    "max_joints": "most joints per leg", "max_oc": "most over-constraints",
    "max_kappa": "largest coupling degree κ", "base": "1: every actuator on the base",
    "no_pa": "1: no parallelogram", "no_inactive": "1: no inactive joint",
    "target": "one target only",
    "sort": "column: order (as written), id, structure, joints, dof, oc, kappa, inactive, "
            "act, known",
    "desc": "1: descending", "group": "0: no grouping by family",
    "eager": "1: load every sketch now (tests)",
}

#: the columns the page's text search looks in
SEARCHED = ("structure", "family", "branch_poc", "platform_poc", "known_mechanism", "assembly",
            "variants", "special_cases")

#: stage counts shown in the summary, in order: key -> label
STAGES = (("enumerated", "branch patterns enumerated"), ("kept", "branch patterns kept"),
          ("branch_candidates", "branches that can contain the target"),
          ("candidate_mechanisms", "candidate mechanisms"),
          ("rejected_by_verification", "rejected by finite motion"),
          ("mixed_classes", "POC classes of legs (mixed)"),
          ("mixed_leg_sets", "class multisets tried (mixed)"),
          ("mixed_options", "assemblies left by the intersection rules (mixed)"),
          ("mixed_options_evaluated", "assemblies built (mixed)"),
          ("rows_before_normal_form", "verified rows before the normal form"),
          ("twin_rows", "other writings of one chain (in variants)"),
          ("special_cases", "special cases listed under their family"),
          ("accepted", "mechanism types in the catalogue"))

_STYLE = """
body{font:14px/1.4 system-ui,sans-serif;margin:1em 2em;color:#222}
h1{font-size:1.5em}h2{font-size:1.15em;margin-top:1.2em}
table{border-collapse:collapse}td,th{padding:3px 8px;vertical-align:top;text-align:left}
.counts td:first-child{text-align:right}
#catalogue th[data-sort]{cursor:pointer;background:#eaf2f8;white-space:nowrap}
#catalogue th[data-sort].on::after{content:" \\25B2"}
#catalogue th[data-sort].on.desc::after{content:" \\25BC"}
tr.family th{background:#f4f6f7;border-top:2px solid #aab7b8;font-weight:600}
tr.row td{border-top:1px solid #e5e8e8}
code{font:13px ui-monospace,monospace;background:#f8f9f9;padding:1px 3px}
.poc{font-size:12px;color:#444;max-width:30em}
.sketch img{width:260px;height:auto;background:#fff}
#filters{position:sticky;top:0;background:#fff;padding:.5em 0;border-bottom:1px solid #ccc}
#filters label{margin-right:1em;white-space:nowrap}#filters input[type=number]{width:4em}
details{margin:.3em 0}.fams{columns:3}
"""

_SCRIPT = r"""
(function(){
const t0=performance.now();
const body=document.querySelector('#catalogue tbody');
const rows=Array.from(body.querySelectorAll('tr.row'));
const heads={};body.querySelectorAll('tr.family').forEach(h=>heads[h.dataset.family]=h);
const $=id=>document.getElementById(id);
const fields=['q','max_joints','max_oc','max_kappa','base','no_pa','no_inactive','target','group'];
const state={sort:'order',desc:false};
function read(){
  const p=new URLSearchParams(location.search);
  new URLSearchParams(location.hash.slice(1)).forEach((v,k)=>p.set(k,v));
  for(const f of fields){const el=$('f-'+f);if(!el||!p.has(f))continue;
    if(el.type==='checkbox')el.checked=p.get(f)!=='0';else el.value=p.get(f);}
  if(p.has('sort'))state.sort=p.get('sort');state.desc=p.get('desc')==='1';
  state.eager=p.get('eager')==='1';
}
function write(){
  const p=new URLSearchParams();
  for(const f of fields){const el=$('f-'+f);if(!el)continue;
    if(el.type==='checkbox'){if(el.checked!==(f==='group'))p.set(f,el.checked?'1':'0');}
    else if(el.value!=='')p.set(f,el.value);}
  if(state.sort!=='order')p.set('sort',state.sort);if(state.desc)p.set('desc','1');
  history.replaceState(null,'','#'+p.toString());
}
function num(el){const v=el.value;return v===''?null:Number(v);}
function key(r){const s=state.sort;
  if(s==='structure'||s==='known'||s==='id'||s==='inactive')return r.dataset[s]||'';
  const v=r.dataset[s];return v===undefined||v===''?Infinity:Number(v);}
function apply(){
  const q=$('f-q').value.trim().toLowerCase(),mj=num($('f-max_joints')),mo=num($('f-max_oc')),
    mk=num($('f-max_kappa')),base=$('f-base').checked,nopa=$('f-no_pa').checked,
    noin=$('f-no_inactive')?$('f-no_inactive').checked:false,
    tg=$('f-target')?$('f-target').value:'',group=$('f-group').checked;
  let shown=0;
  for(const r of rows){const d=r.dataset;let ok=true;
    if(q&&!d.text.includes(q))ok=false;
    if(mj!==null&&Number(d.joints)>mj)ok=false;
    if(mo!==null&&Number(d.oc)>mo)ok=false;
    if(mk!==null&&(d.kappa===''||Number(d.kappa)>mk))ok=false;
    if(base&&d.act!=='0')ok=false;
    if(nopa&&d.pa!=='0')ok=false;
    if(noin&&d.inactive)ok=false;
    if(tg&&d.target!==tg)ok=false;
    r.hidden=!ok;if(ok)shown++;}
  const order=rows.slice().sort((a,b)=>{const x=key(a),y=key(b);
    let c=x<y?-1:x>y?1:0;if(state.desc)c=-c;return c||Number(a.dataset.order)-Number(b.dataset.order);});
  const groups=[],byFam={};
  for(const r of order){const f=group?r.dataset.family:'all';
    if(!byFam[f]){byFam[f]=[];groups.push(f);}byFam[f].push(r);}
  const frag=document.createDocumentFragment();
  for(const h of Object.values(heads))h.hidden=true;
  for(const f of groups){const h=heads[f];
    if(group&&h){const n=byFam[f].filter(r=>!r.hidden).length;h.hidden=n===0;
      h.querySelector('.n').textContent=n+(n===1?' row':' rows');frag.appendChild(h);}
    for(const r of byFam[f])frag.appendChild(r);}
  for(const h of Object.values(heads))if(!group)frag.appendChild(h);
  body.appendChild(frag);
  $('visible-count').textContent=shown;
  document.querySelectorAll('#catalogue th[data-sort]').forEach(th=>{
    th.classList.toggle('on',th.dataset.sort===state.sort);th.classList.toggle('desc',state.desc);});
}
document.querySelectorAll('#catalogue th[data-sort]').forEach(th=>th.addEventListener('click',()=>{
  if(state.sort===th.dataset.sort)state.desc=!state.desc;else{state.sort=th.dataset.sort;state.desc=false;}
  apply();write();}));
document.querySelectorAll('#filters input,#filters select').forEach(el=>
  el.addEventListener('input',()=>{apply();write();}));
read();apply();
const show=i=>{if(!i.getAttribute('src'))i.src=i.dataset.src;};
const io=!state.eager&&'IntersectionObserver' in window?new IntersectionObserver(es=>{
  for(const e of es)if(e.isIntersecting){show(e.target);io.unobserve(e.target);}},
  {rootMargin:'1500px'}):null;
const near=i=>{const b=i.getBoundingClientRect();
  return b.height>0&&b.top<innerHeight+1500&&b.bottom>-1500;};
rows.forEach(r=>{const i=r.querySelector('img');if(!i)return;
  i.addEventListener('load',()=>{i.dataset.drawn=i.naturalWidth;});
  if(io&&!near(i))io.observe(i);else show(i);});
document.body.dataset.renderMs=Math.round(performance.now()-t0);
document.body.dataset.ready='1';
})();
"""

_SIZE = re.compile(r'width="([\d.]+)pt" height="([\d.]+)pt"')


def _e(value) -> str:
    return html.escape("" if value is None else str(value), quote=True)


def _summary(summaries, rows) -> str:
    parts = ["<h2>Summary</h2>"]
    for target, counts in summaries:
        lines = [f"<tr><td>{counts[k]}</td><td>{_e(label)}</td></tr>"
                 for k, label in STAGES if k in counts]
        parts.append(f"<h3>{_e(target)}</h3><table class=counts>{''.join(lines)}</table>")
    by_length, by_family = {}, {}
    for row in rows:
        by_length[row["joints_per_leg"]] = by_length.get(row["joints_per_leg"], 0) + 1
        by_family[row["family"]] = by_family.get(row["family"], 0) + 1
    lengths = "".join(f"<tr><td>{n}</td><td>with legs of {k} joints</td></tr>"
                      for k, n in sorted(by_length.items()))
    families = "".join(f"<li>{n} × <code>{_e(f)}</code></li>" for f, n in
                       sorted(by_family.items(), key=lambda item: (-item[1], item[0])))
    parts.append(f"<h3>Rows per leg length</h3><table class=counts>{lengths}</table>"
                 f"<details><summary>{len(by_family)} families (rows per family)</summary>"
                 f"<ol class=fams>{families}</ol></details>")
    return "".join(parts)


def _filters(targets, total, inactive=False) -> str:
    target = ""
    if len(targets) > 1:
        options = "".join(f"<option>{_e(t)}</option>" for t in targets)
        target = f"<label>target <select id=f-target><option value=''>all</option>{options}" \
                 f"</select></label>"
    return ("<div id=filters>"
            "<label>search <input id=f-q type=search placeholder='structure, POC, name'></label>"
            "<label>joints per leg ≤ <input id=f-max_joints type=number min=0></label>"
            "<label>over-constraints ≤ <input id=f-max_oc type=number min=0></label>"
            "<label>κ ≤ <input id=f-max_kappa type=number min=0></label>"
            "<label><input id=f-base type=checkbox> actuators on the base</label>"
            "<label><input id=f-no_pa type=checkbox> no parallelogram</label>"
            + ("<label><input id=f-no_inactive type=checkbox> no inactive joint</label>"
               if inactive else "") +
            f"{target}<label><input id=f-group type=checkbox checked> group by family</label>"
            f"<b><span id=visible-count>{total}</span> of {total} rows shown</b></div>")


def _listed(label, text) -> str:
    """The structures of a ``variants`` or ``special_cases`` cell, one per line."""
    items = [t for t in str(text or "").split(" | ") if t]
    if not items:
        return ""
    codes = "".join(f"<br><code>{_e(t)}</code>" for t in items)
    return f"<br><span class=listed>{_e(label)} ({len(items)}):{codes}</span>"


def _row_html(order, row, families, size, inactive) -> str:
    distance = actuator_distance(row)
    kappa = row.get("coupling_degree")
    text = " ".join(str(row.get(k) or "") for k in SEARCHED).lower()
    attrs = {"id": row["id"], "order": order, "family": families[row["family"]],
             "target": row["target"], "score": row["score"], "joints": row["joints_per_leg"],
             "dof": row["dof"], "oc": row["over_constraints"],
             "kappa": "" if kappa in (None, "") else kappa,
             "act": "" if distance is None else distance, "pa": parallelograms(row),
             "structure": row["structure"], "known": row.get("known_mechanism") or "",
             "text": text}
    if inactive:
        attrs["inactive"] = row.get("inactive_joints", "")
    data = " ".join(f'data-{k}="{_e(v)}"' for k, v in attrs.items())
    sketch = ""
    if size is not None:
        sketch = (f'<a href="sketches/{_e(row["id"])}.svg"><img data-src="sketches/'
                  f'{_e(row["id"])}.svg" width="260" height="{size}" '
                  f'alt="sketch of {_e(row["id"])}"></a>')
    status = "" if row.get("status", "accepted") == "accepted" else \
        f"<br><b>{_e(row.get('status'))}</b>: {_e(row.get('reason'))}"
    cells = [f"<td class=sketch>{sketch}</td>",
             f'<td>{_e(row["id"])}<br><a href="{_e(row["mechanism_file"])}">mechanism file</a>'
             f"{status}</td>",
             f"<td><code>{_e(row['structure'])}</code></td>",
             f"<td>{_e(row['joints_per_leg'])}</td>", f"<td>{_e(row['dof'])}</td>",
             f"<td>{_e(row['over_constraints'])}</td>", f"<td>{_e(attrs['kappa'])}</td>"]
    if inactive:
        cells.append(f"<td>{_e(attrs['inactive'])}</td>")
    cells += [f"<td>{_e(row.get('actuation'))}</td>", f"<td>{_e(attrs['known'])}</td>",
              f"<td class=poc>platform {_e(row['platform_poc'])}<br>legs "
              f"{_e(row['branch_poc'])}<br>{_e(row.get('assembly'))}"
              f"{_listed('also written', row.get('variants'))}"
              f"{_listed('special cases', row.get('special_cases'))}</td>"]
    return f'<tr class="row" {data}>{"".join(cells)}</tr>'


def page_html(rows, summaries, sketches=None) -> str:
    """The page's HTML text.

    ``rows`` are ranked rows (with the :data:`gapoc.synth.ranking.RANK_FIELDS`)
    in catalogue order; ``summaries`` is ``[(target, counts), ...]``;
    ``sketches`` maps a row id to its SVG text (``None``: no sketches).
    """
    sketches = sketches or {}
    inactive = any("inactive_joints" in row for row in rows)
    families, heads = {}, {}
    for row in rows:
        if row["family"] not in families:
            key = f"f{len(families)}"
            families[row["family"]] = key
            heads[key] = row["family"]
    sizes = {}
    for row_id, svg in sketches.items():
        match = _SIZE.search(svg)
        sizes[row_id] = round(260 * float(match.group(2)) / float(match.group(1))) if match \
            else 260
    columns = [("", None), ("id", "id"), ("structure", "structure"),
               ("joints per leg", "joints"), ("DOF", "dof"), ("over-constraints", "oc"),
               ("κ", "kappa")] + ([("inactive joints", "inactive")] if inactive else []) + \
              [("actuation", "act"), ("known mechanism", "known"), ("POC, assembly", None)]
    header = "".join(f'<th data-sort="{k}">{_e(n)}</th>' if k else f"<th>{_e(n)}</th>"
                     for n, k in columns)
    width = len(columns)
    body = []
    for key, name in heads.items():
        body.append(f'<tr class="family" data-family="{key}"><th colspan="{width}">family '
                    f'<code>{_e(name)}</code> · <span class="n"></span></th></tr>')
    body += [_row_html(k, row, families, sizes.get(row["id"]), inactive)
             for k, row in enumerate(rows)]
    targets = [t for t, _ in summaries]
    title = "gapoc catalogue: " + ", ".join(targets)
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{_e(title)}</title><style>{_STYLE}</style></head><body>"
            f"<h1>{_e(title)}</h1><p>Rows in catalogue order (practical score, lower first; "
            "see <code>gapoc.synth.ranking</code>). Paste a structure into "
            "<code>gapoc analyze</code> to analyse it. Data: <a href=\"catalogue.csv\">"
            f"catalogue.csv</a>.</p>{_summary(summaries, rows)}<h2>Mechanisms</h2>"
            f"{_filters(targets, len(rows), inactive)}<table id=catalogue><thead><tr>{header}</tr>"
            f"</thead><tbody>{''.join(body)}</tbody></table>"
            f"<script>{_SCRIPT}</script></body></html>\n")
