# Writes tests/data/decks/shuttle-1972-sample.nml from configs/cases/shuttle-1972-sample.json
# (run from the source root: python3 tests/data/decks/make_shuttle_deck.py).
import json
J=json.load(open('configs/cases/shuttle-1972-sample.json'))
LBM=0.45359237; LBF=LBM*9.80665; QF=LBF/(0.3048**2)
out=[]
def g(x, sig=10):
    if x==0: return '0.'
    s='%.*E'%(sig-1,x)
    m,e=s.split('E'); e=int(e)
    m=m.rstrip('0')
    if m.endswith('.'): pass
    return '%sE%+03d'%(m,e) if e!=0 else m if '.' in m else m+'.'
def card(name, vals, sub=''):
    # continuation lines: 4 values per line as in Figure 9-23's echo
    head=' %s%s = '%(name,sub)
    line=head
    lines=[]
    for k,v in enumerate(vals):
        t=v+', '
        if len(line)+len(t.rstrip())>72:
            lines.append(line.rstrip()); line='     '
        line+=t
    lines.append(line.rstrip())
    out.extend(lines)
def R(vals, sig=10): return [g(v,sig) for v in vals]
def I(vals): return [str(v) for v in vals]
st=J['stages']; ev=J['thrust_events']; srm=J['srm']
# ---- printed in Figure 9-23 (lines 4094-4196): FPRFAC..MSWCH and WTJET..ZREF, as printed
for h in ['RAGMOP manual 9.5 sample problem (SRM shuttle, 049 orbiter), nominal parameters.',
          'FPRFAC..MSWCH, WTJET..ZREF as printed in Figure 9-23, except FPRFAC (the print',
          'has three values for a scalar; taken from the sample JSON). The rest, lost with',
          'the namelist page, converted back to namelist units from',
          'configs/cases/shuttle-1972-sample.json. Lines outside the group are skipped by',
          'NAMELIST READ, like the control cards of Figure 9-18. The SRM tables keep 15 of',
          'the sample JSON 23 nodes: SRMTTB, SRMFTB and SRDWTB are dimensioned (15).']:
    out.append(h)
out.append(' $INPUT')
out.append(" HEAD = 'SRM SHUTTLE 049 ORBITER, 3G THRUST, TAILWIND',")
card('FPRFAC',R([J['payload']['fpr_fraction']]))  # printed line has 3 zeros for a scalar: not trusted
card('FUELIQ',['.1000000E-01'])
card('GAFFCT',['0.'])
card('GLIM',['4*.1000000E+20','.3000000E+01','10*.1000000E+20'])
card('GZERO',['.9806650E+01'])
card('H',['-.5750000E-05'])
card('HEDWND',['0.'])
card('HMN',['.2500000E+00'])
card('IPR',['0'])
card('JORB',['0'])
card('JTHR',['+1','+1','+1','+1','+0'])
card('JUMP',['1'])
card('KBACK',['0'])
card('KCDPHI',['+1','+2','+3','+4'])
card('KDB',['4*0','1','7*0','1','1','4*0','1','1'])
card('KIND',['1'])
card('KP',['2','1'])
card('KRDER',['3'])
card('KY',['0','0'])
card('LAST',['0'])
card('LPRINT',['1'])
card('MOMBAL',['1'])
card('MSWCH',['+0','+0','+0','+0','+1'])
card('WTJET',['.0000000E+00','.8250000E+05','.0000000E+00','.3721783E+06'])
card('WTLAND',['0.'])
card('XGP',['-.4795570E+02','-.4795520E+02','-.4795520E+02'])
card('XLEN',['.2127440E+02','.0000000E+00'])
card('XREF',['-.2633980E+02','.0000000E+00'])
card('YGP',['.0000000E+00','-.1346200E+01','.1346200E+01'])
card('ZGP',['-.1950770E+02','-.1684020E+02','-.1684020E+02'])
card('ZREF',['-.1173480E+02','.0000000E+00'])
# ---- lost page, completed from configs/cases/shuttle-1972-sample.json in namelist units
L=J['launch']
card('ALAT',R([L['geodetic_latitude_deg']]))
card('ALONG',R([-L['longitude_deg']]))
card('AZ',R([L['azimuth_deg']]))
card('W01',R([L['liftoff_mass_kg']/LBM]))
W=J['wind']
card('NWIND',[str(len(W['altitude_m']))])
card('ALTTBL',R(W['altitude_m'])); card('WTBL',R(W['speed_m_s'])); card('AZWTBL',R(W['azimuth_deg']))
card('NOEVNT',['4','1'])
a=st[0]['aero']
for var,key in [('PNM','mach'),('CA0','ca0'),('CAALP','ca_alpha_per_deg'),('CN0','cn0'),('CNALP','cn_alpha_per_deg'),('CYBETA','cy_beta_per_deg'),('CM0','cm0'),('CMALP','cm_alpha_per_deg'),('CLBETA','cl_beta_per_deg'),('CNBETA','cn_beta_per_deg')]:
    vals=a[key]
    if all(v==0 for v in vals): continue
    card(var,R(vals),'(1,1)')
bf=st[0]['base_force']
card('ALTBAS',R(bf['altitude_m']),'(1,1)'); card('BAXIAL',R([f/LBF for f in bf['force_N']]),'(1,1)')
for s in (0,1):
    cg=st[s]['cg']; sub='(1,%d)'%(s+1)
    card('TBDWT',R([m/LBM for m in cg['delta_mass_kg']]),sub)
    card('TXCG',R(cg['x_m']),sub); card('TZCG',R(cg['z_m']),sub)
# stage-2 thrust points: printed as zero in Figure 9-23, taken from the sample JSON
card('TTBL',R(st[0]['pitch']['time_s'])); card('CPTBL',R(st[0]['pitch']['angle_deg']))
card('TOBL',R(st[1]['pitch']['time_s'])); card('CPOTBL',R(st[1]['pitch']['angle_deg']))
card('SRMAE',R([srm['exit_area_m2']])); card('SRMPRP',R([srm['propellant_mass_kg']/LBM]))
# SRMTTB/SRMFTB/SRDWTB are dimensioned (15) (9.2, Table 9-9); the sample JSON has 23 nodes.
# Keep 15: drop the nodes inside the nearly linear stretches 0-12 s and 66-70 s.
keep=[k for k,t in enumerate(srm['time_s']) if t not in (2.0,4.0,6.0,8.0,10.0,67.038741,68.0,69.489619)]
assert len(keep)==15
card('SRMTTB',R([srm['time_s'][k] for k in keep]))
card('SRMFTB',R([srm['thrust_sl_N'][k]/LBF for k in keep]))
card('SRDWTB',R([srm['mass_overboard_kg'][k]/LBM for k in keep]))
gp=srm['gimbal_points']
card('SRXGP',R([p['x_m'] for p in gp])); card('SRYGP',R([p['y_m'] for p in gp])); card('SRZGP',R([p['z_m'] for p in gp]))
card('SRXCGF',R([srm['aim_point_m']['x']])); card('SRZCGF',R([srm['aim_point_m']['z']]))
card('TAUT',R([e['duration_s'] for e in ev]))
card('TNE',sum([[str(e['liquid_engines'])+'.',str(e['srm_engines'])+'.','0.','0.'] for e in ev],[]))
card('FLBS',['%d*%s'%(len(ev),g(ev[0]['thrust_vac_per_engine_N']/LBF))])
card('WDOT',['%d*%s'%(len(ev),g(ev[0]['mass_flow_per_engine_kg_s']/LBM))])
card('AE',['%d*%s'%(len(ev),g(ev[0]['exit_area_per_engine_m2']))])
card('S',['4*%s'%g(ev[0]['reference_area_m2']),'0.'])
card('TLIFT',R([J['control']['vertical_rise_end_s']]))
card('QALPM',['3000.'])
card('NMAX',['30'])
T=J['optimization']['terminal']
card('END',[g(c['tolerance']).replace('E','D') for c in T])
P=J['payload']
card('SCALE',R([P['tank_scale']])); card('DVOMS',R([P['oms_delta_v_m_s']/0.3048])); card('OMSISP',R([P['oms_isp_s']]))
card('CORBWT',R([P['constant_orbiter_mass_kg']/LBM])); card('VISPO',R([P['orbiter_isp_s']]))
card('NPARBN',['1' if J['parallel_burn'] else '0'])
out.append(' $END')
body='\n'.join(out)+'\n'
for l in out: assert len(l)<=80, l
open('tests/data/decks/shuttle-1972-sample.nml','w').write(body)

