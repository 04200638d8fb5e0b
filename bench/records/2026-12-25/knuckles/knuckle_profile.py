#!/usr/bin/env python3
"""knuckle_profile.py ASSET.glb...: where each finger's knuckle crest lies against the rig's MCP joint.

For the index, middle, ring and small finger of a hand asset in its bind pose: from s = -36 to
+21 mm along the proximal phalanx's axis (s = 0 at the rig's MCP joint, + towards the PIP), a
ray cast from the back of the hand and one from the palm along the finger's flexion-plane
normal; prints s: dorsal height / palmar depth of the skin (mm from the joint's axis). The
dorsal crest (the largest dorsal height) is where the metacarpal head shows on the skin.
Pure Python (no numpy): reads the glTF binary itself. Run: python3 knuckle_profile.py
assets/left.glb assets/makehuman_left.glb
"""
import json, struct
def load(path):
    b = open(path,'rb').read()
    n = struct.unpack_from('<I', b, 12)[0]
    js = json.loads(b[20:20+n]); off = 20+n
    bl = struct.unpack_from('<I', b, off)[0]; bin_ = b[off+8:off+8+bl]
    def acc(i):
        a = js['accessors'][i]; bv = js['bufferViews'][a['bufferView']]
        comp = {5126:('f',4),5121:('B',1),5123:('H',2),5125:('I',4)}[a['componentType']]
        k = {'SCALAR':1,'VEC2':2,'VEC3':3,'VEC4':4,'MAT4':16}[a['type']]
        st = bv.get('byteStride', comp[1]*k); o = bv.get('byteOffset',0)+a.get('byteOffset',0)
        return [struct.unpack_from('<'+comp[0]*k, bin_, o+st*j) for j in range(a['count'])]
    prim = js['meshes'][0]['primitives'][0]['attributes']
    ind = acc(js['meshes'][0]['primitives'][0]['indices']); tris=[tuple(ind[i][0] for i in range(k,k+3)) for k in range(0,len(ind),3)]
    pos = acc(prim['POSITION']); J = acc(prim['JOINTS_0']); W = acc(prim['WEIGHTS_0'])
    skin = js['skins'][0]
    # world transforms of nodes
    nodes = js['nodes']; parent = {}
    for i,nd in enumerate(nodes):
        for c in nd.get('children',[]): parent[c]=i
    def local(nd):
        t = nd.get('translation',[0,0,0]); r = nd.get('rotation',[0,0,0,1]); s = nd.get('scale',[1,1,1])
        x,y,z,w = r
        R = [[1-2*(y*y+z*z), 2*(x*y-z*w), 2*(x*z+y*w)],[2*(x*y+z*w),1-2*(x*x+z*z),2*(y*z-x*w)],[2*(x*z-y*w),2*(y*z+x*w),1-2*(x*x+y*y)]]
        M = [[R[i][j]*s[j] for j in range(3)]+[t[i]] for i in range(3)]+[[0,0,0,1]]
        if 'matrix' in nd:
            m = nd['matrix']; M = [[m[j*4+i] for j in range(4)] for i in range(4)]
        return M
    def mul(A,B): return [[sum(A[i][k]*B[k][j] for k in range(4)) for j in range(4)] for i in range(4)]
    memo = {}
    def world(i):
        if i in memo: return memo[i]
        M = local(nodes[i]); 
        if i in parent: M = mul(world(parent[i]), M)
        memo[i]=M; return M
    names = {nodes[j]['name']: (ji, [world(j)[r][3] for r in range(3)]) for ji,j in enumerate(skin['joints'])}
    return pos, J, W, names, tris


import math, sys
def sub(a,b): return [a[i]-b[i] for i in range(3)]
def add(a,b): return [a[i]+b[i] for i in range(3)]
def sc(a,k): return [x*k for x in a]
def dot(a,b): return sum(a[i]*b[i] for i in range(3))
def cross(a,b): return [a[1]*b[2]-a[2]*b[1], a[2]*b[0]-a[0]*b[2], a[0]*b[1]-a[1]*b[0]]
def nrm(a): n=math.sqrt(dot(a,a)); return [x/n for x in a]
def hit(o,d,tris,P):
    best=None
    for t in tris:
        a,b,c=P[t[0]],P[t[1]],P[t[2]]
        e1=sub(b,a); e2=sub(c,a); p=cross(d,e2); det=dot(e1,p)
        if abs(det)<1e-9: continue
        inv=1/det; tv=sub(o,a); u=dot(tv,p)*inv
        if u<0 or u>1: continue
        q=cross(tv,e1); v=dot(d,q)*inv
        if v<0 or u+v>1: continue
        tt=dot(e2,q)*inv
        if tt>0 and (best is None or tt<best): best=tt
    return best
for f in sys.argv[1:]:
    pos,J,W,names,tris = load(f)
    P=[[1000*c for c in p] for p in pos]
    print('==', f)
    for fin in ['index','middle','ring','pinky']:
        g = lambda k: [1000*c for c in names[fin+'-finger-'+k][1]]
        mcp, pip = g('phalanx-proximal'), g('phalanx-intermediate')
        u = nrm(sub(pip,mcp)); lat = nrm(cross(u,[1,0,0])); dors = nrm(cross(lat,u))
        if dot(dors,[-1,0,0])<0: dors=[-c for c in dors]
        out=[]
        for s in range(-36, 22, 3):
            base = add(mcp, sc(u,s))
            td = hit(add(base,sc(dors,60)), sc(dors,-1), tris, P)
            tp = hit(add(base,sc(dors,-60)), dors, tris, P)
            out.append('%d:%s/%s'%(s, '%.1f'%(60-td) if td else '-', '%.1f'%(60-tp) if tp else '-'))
        print(fin, ' '.join(out))
