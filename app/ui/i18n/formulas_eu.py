"""The formula overlay in Basque (the lecture's terms: ingurune argia, isla barreiatua,
ispilu-isla, ahuldura, argi-fokua, igorpena, lanbroa, nahasketa, itzaldura).

`{name}` fields are formulas or GL names filled in by app.ui.formulas; `code`, **bold** and
*italics* are Markdown."""

STRINGS: dict[str, str] = {
    # Titles
    "h_lighting": "Argiztatze eredua",
    "h_ambient": "Ingurune argia",
    "h_emission": "Igorpena",
    "h_diffuse": "Isla barreiatua",
    "h_specular_blinn": "Ispilu-isla (Blinn)",
    "h_specular_phong": "Ispilu-isla (Phong)",
    "h_attenuation": "Ahuldura",
    "h_spot": "Argi-fokua",
    "h_shading": "Itzaldura",
    "h_scanline": "Ekorketa-lerroa",
    "h_fog": "Lanbroa",
    "h_blend": "Nahasketa",
    # Labels
    "values_label": "**Eszena honetako balioekin:**",
    "pixel_label": "**Hautatutako pixelean:**",
    "light_label": "{gl} ({kind}):",
    "kind_directional": "argi norabideduna",
    "kind_point": "argi puntuala",
    "kind_spot": "argi-fokua",
    "otherwise": "bestela",
    "result": "emaitza",
    # Errata: the label, what runs
    "note_label": "**Oharra ({e}).**",
    "status_lecture": "Eszena honek apunteen forma kalkulatzen du.",
    "status_gl": "Eszena honek OpenGL-ren forma kalkulatzen du.",
    # The whole equation
    "no_lights": "Ez dago argirik piztuta: ingurune argi orokorra eta igorpena baino ez.",
    "sum_lights": "Batura piztuta dauden {n} argien gainean egiten da.",
    "mixed_spot": "Argi-fokuak ez diren argientzat {c}.",
    "mixed_d": "Argi norabidedunentzat eta ahuldurarik gabekoentzat {d}.",
    "separate_specular": "{gl}: ispilu-isla bereiz mugatzen da [0, 1] tartera, eta gero "
    "gainerakoari gehitzen zaio.",
    "two_side": "Bi aldeko argiztapena: atzeko aurpegiek atzeko materiala eta {n} erabiltzen "
    "dituzte.",
    "color_material": "{gl}: objektuaren kolorea (`glColor`) materialaren parametro baten ordez "
    "erabiltzen da.",
    "lighting_off": "Argiztapena desgaituta dago (`glDisable(GL_LIGHTING)`): pixelaren kolorea "
    "objektuaren kolorea da (`glColor`).",
    # At a pixel
    "pixel_nv": "Normala {n} eta ikuslearen bektorea {v}.",
    "pixel_sum": "Batura, [0, 1] tartera mugatu aurretik (pixelaren kolorea):",
    "pixel_clamped": "Pixelaren kolorea, mugatu ondoren (lanbroa eta nahasketa baino lehen): "
    "{c}.",
    # Ambient, emission
    "ambient_text": "{a}: ingurune argi orokorra (*global ambient light*); {m}: materialaren "
    "ingurune-koefizientea; {s}: argiaren ingurune intentsitatea. {x} eragileak osagai "
    "bakoitza biderkatzen du.",
    "emission_text": "{m}: objektuak berak igortzen duen argia ({gl}); ez du argi-iturririk "
    "behar.",
    "inactive_emission": "Materialak ez du igorpenik: {m}.",
    # Diffuse
    "diffuse_text": "{n}: gainazalaren normal unitarioa; {l}: puntutik argirainoko bektore "
    "unitarioa (argi norabidedunetan, GL_POSITION-en (x, y, z) bektorea, argirantz begira).",
    "E7_note": "Apunteek {lecture} idazten dute; OpenGL-k {gl} erabiltzen du. Idatzi bezala, "
    "alde ilunean biderkagaia negatiboa da eta argia kendu egiten du.",
    # Specular
    "f_def": "{cond} denean {f1}, bestela {f0}: alde ilunean ez dago distirarik.",
    "v_infinite": "{v}: ikuslea infinituan dago ({gl} desaktibatuta).",
    "v_local": "{v}: puntutik ikuslerainoko bektore unitarioa (ikusle lokala, {gl} "
    "aktibatuta).",
    "shininess": "Distira: {m} ({gl}).",
    "E1_note": "Apunteek {lecture} idazten dute; OpenGL-k {gl} kalkulatzen du. Apunteen forma "
    "ez dago {n} normalaren menpe: argi norabidedun batekin eta ikusle infinituarekin distira "
    "bera ageri da nonahi.",
    "E2_note": "Apunteek {lecture} idazten dute; OpenGL-k {gl} kalkulatzen du. Idatzi bezala, "
    "{m} bikoitia denean alde ilunean ere distira agertzen da (argiak jotzen ez duen aldeko "
    "ertz distiratsu bat), eta {m} zatikia denean NaN "
    "ateratzen da (zenbaki negatibo baten berreketa); CPUa eta GPUa ez datoz bat.",
    # Attenuation
    "attenuation_text": "{dist}: argiaren {pos} posizioaren eta {p} puntuaren arteko "
    "distantzia; {sc}, {sl} eta {sq}: ahuldura konstantea, lineala eta koadratikoa.",
    "E4_note": "Apunteek {rule} baldintza jartzen dute; OpenGL-k ez du baldintzarik (lehenetsia "
    "(1, 0, 0) da). Batura txiki batek argia handitu egiten du iturritik hurbil: {sc} bada, "
    "10 aldiz. Iturrian bertan (distantzia 0) d = 1/s_c da; s_c = 0 denean ez dago "
    "definituta (∞), eta kalkuluak izendatzailea behetik mugatzen du, 10⁻⁶ baliora, zeroz ez "
    "zatitzeko: "
    "horregatik agertzen da d = 1000000 bezalako zenbaki finitu handi bat.",
    "E4_status": "Baldintza hori ez da kalkuluaren parte: eszena honek koefizienteak diren "
    "bezala erabiltzen ditu.",
    "E4_ok": "{sum}: apunteen baldintza betetzen da; iturrian bertan {d}.",
    "E4_bad": "{sum}: apunteen baldintza ez da betetzen; iturrian bertan {d}.",
    "E4_undefined": "{d} (ez dago definituta: {sc} denez, izendatzailea 0 da bertan; kalkuluak "
    "behetik mugatzen du, {floor} baliora, zeroz ez zatitzeko, eta horregatik ematen du "
    "{guarded} zenbaki finitu handia)",
    "E5_note": "Apunteek {lecture} idazten dute: {amb} ingurune argia ez da ahultzen; OpenGL-k "
    "{gl} kalkulatzen du. Ahuldura piztuta dagoenean, argi bakoitzaren ingurune argia "
    "desberdina da bi formetan.",
    "inactive_attenuation": "Ahuldurarik ez: argi norabidedunak edo (1, 0, 0) koefizienteak, "
    "beraz {d}.",
    # Spotlight
    "spot_text": "{l}: argiaren bektorea; {dir}: konoaren bektorea; {exp}: ahuldura-faktorea; "
    "{cut}: konoaren erdi-angelua ({gl}).",
    "E6_note": "Apunteek {lecture} idazten dute, konorik gabe; OpenGL-k ebaketa-angelu bat ere "
    "badu: konotik kanpo {c}. Konorik gabe, argiak ez du ertz zorrotzik.",
    "inactive_spot": "Eszenan ez dago argi-fokurik.",
    # Shading
    "shading_flat": "Itzaldura konstantea (*flat shading*, `glShadeModel(GL_FLAT)`): "
    "triangeluko pixel guztiek kolore bera dute.",
    "shading_gouraud": "Gouraud (`glShadeModel(GL_SMOOTH)`, lehenetsia): intentsitatea "
    "erpinetan kalkulatzen da eta barneko pixeletan interpolatzen da.",
    "shading_phong": "Phong: erpinetako bektore normala barneko pixeletan interpolatzen da, eta "
    "pixel bakoitzean intentsitatea kalkulatzen da. OpenGL 2.1en funtzio finkoak ez du hori "
    "egiten (erpinetan bakarrik argiztatzen du); gure GLSL programak eta CPUak bai.",
    "E8_note": "Apunteek «OpenGL: poligonoko erpin baten balioa hartu» diote; OpenGL-k, "
    "zehazki, triangeluaren **azken** erpinaren kolorea hartzen du (erpin probokatzailea). Erpinek "
    "kolore desberdinak badituzte, zein erpin den jakitea garrantzitsua da.",
    "E8_lecture": "Eszena honek apunteen forma kalkulatzen du: poligonoaren normala, "
    "triangeluaren erdigunean argiztatuta.",
    "E8_gl": "Eszena honek OpenGL-ren forma kalkulatzen du: azken erpinaren kolorea.",
    "phong_normalize": "Interpolatutako {np} normala ez da unitarioa: pixel bakoitzean "
    "normalizatzen da, {n}, argiztatu aurretik.",
    "interp_perspective": "Interpolazioa perspektiba-zuzena da (GPUen lehenetsia); apunteen "
    "formulak pantailako interpolazio linealarenak dira, eta aldea perspektiba handiko "
    "triangeluetan ikusten da.",
    "interp_screen": "Interpolazioa pantailan lineala da, apunteen formuletan bezala (GLSL-ko "
    "{gl}).",
    "scanline_text_I": "{q1}, {q2} eta {q3}: erpinetako intentsitateak; {qa} eta {qb}: {y} "
    "lerroak triangeluaren ertzak ebakitzen dituen puntuetakoak; {qp}: {xa} eta {xb} arteko "
    "{x} pixelarena.",
    "scanline_text_N": "{q1}, {q2} eta {q3}: erpinetako normalak; {qa} eta {qb}: {y} lerroak "
    "triangeluaren ertzak ebakitzen dituen puntuetakoak; {qp}: {xa} eta {xb} arteko {x} "
    "pixelarena.",
    "scanline_incremental": "Eraginkortasuna handitzeko, lerro bereko pixel batetik "
    "hurrengora:",
    "scanline_flat": "Itzaldura konstantean ez dago ezer interpolatzeko: triangelu osoak kolore "
    "bakarra du.",
    # Fog
    "fog_text": "{cp}: pixelaren kolorea; {cfog}: lanbroaren kolorea (grisa normalean); {phi}: "
    "lanbroaren koefizientea, [0, 1] tartera mugatua.",
    "fog_z_eye_z": "{z}: ikuspuntuarekiko sakonera, begiaren espazioko |z| (Mesa-k bezala).",
    "fog_z_radial": "{z}: ikuspunturainoko distantzia erradiala, {p}.",
    "fog_gl": "OpenGL-k {gl} kalkulatzen du, non {rel}.",
    "fog_linear_ok": "Modu linealean apunteen {phi} OpenGL-renarekin bat dator.",
    "E3_note": "Apunteek {lecture} idazten dute, lanbroaren kolorearen pisu gisa; OpenGL-k {gl} "
    "erabiltzen du, pixelaren kolorearen pisu gisa. Idatzi bezala alderantziz dago: hurbileko "
    "objektuak lanbroz erabat estalita geratzen dira.",
    "inactive_fog": "Lanbroa desgaituta dago ({gl}).",
    # Blending
    "blend_text": "Iturria (*source*) {src}: kolore berria; xedea (*destination*) {dst}: "
    "dagoeneko pantailan dagoen kolorea; {sigma} eta {delta}: iturriko eta xedeko "
    "nahasmen-faktoreak.",
    "blend_clamp": "Emaitza [0, 1] tartera mugatzen da eta 8 bitetan gordetzen da.",
    "blend_object": "**{name}** objektua, {gl}:",
    "blend_order": "Objektu gardenak marrazteko ordena oso garrantzitsua da: lehenik opakoak, "
    "gero {gl} eta gardenak atzetik aurrera.",
    "inactive_blend": "Nahasketa desgaituta dago ({gl}).",
    # The pixel record (issue 10): where the numbers come from
    "at_provoking": "**Erpin probokatzailean** (triangeluaren {k}. erpina; GL-k azkena hartzen "
    "du, eta triangelu osoak haren kolorea du):",
    "at_centroid": "**Triangeluaren zentroidean**, aurpegiaren normalarekin (E8, apunteen "
    "itzaldura konstantea):",
    "gouraud_no_lighting": "Gouraud itzalduran triangelu barruan ez da argiztapenik "
    "kalkulatzen: ekuazioa erpinetan ebazten da, eta haien koloreak interpolatzen dira.",
    "scan_vertices_I": "Erpinetako koloreak, pantailako y-ren arabera ordenatuta (1 = goian):",
    "scan_vertices_N": "Erpinetako normalak, pantailako y-ren arabera ordenatuta (1 = goian):",
    "scan_line": "Ekorketa-lerroa {ys}; a puntua {edge} ertzean, b puntua 1-3 ertzean:",
    "scan_step": "Gehikuntzaz, {d}: {x0} pixeletik {n} pauso, eta balio hau lortzen da: {got}.",
    "scan_perspective_I": "Interpolazio perspektiba-zuzena: pixelaren "
    "pisuak {w} dira, pantailakoak {lam}; kolorea {v}, eta pantailako formularekiko aldea {d}.",
    "scan_perspective_N": "Interpolazio perspektiba-zuzena: pixelaren "
    "pisuak {w} dira, pantailakoak {lam}; normala {v}, eta pantailako formularekiko aldea {d}.",
    "scan_screen_I": "Pantaila-espazioko interpolazioa: {v} da pixelaren kolorea, lanbroa "
    "baino lehen.",
    "scan_screen_N": "Pantaila-espazioko interpolazioa: {v} da pixelaren normala, "
    "normalizatu aurretik.",
    "scan_phong_n": "Normalizatuta, {n}; argiztapen-ekuazioa pixel honetan ebazten da normal "
    "horrekin.",
    "scan_none_clipped": "Hurbileko edo urruneko planoak triangelua mozten du: pantailako "
    "erpinak ez dira jatorrizkoak, eta ekorketa-lerroaren zenbakiak ez dira erakusten.",
    "scan_none_degenerate": "Triangelua lerro bat da pixel honetan (x_a = x_b): "
    "ekorketa-lerroaren formulak zeroz zatitzen dira.",
    "at_provoking_short": "**Erpin probokatzailean ({k}. erpina):**",
    "at_centroid_short": "**Triangeluaren zentroidean (E8):**",
}
